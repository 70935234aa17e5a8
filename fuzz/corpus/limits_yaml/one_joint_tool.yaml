joints: [a]
dq_max: [1]
ddq_max: [1]
dddq_max: [1]
tau_max: [1]
dtau_max: [1]
tool: {linear_velocity_max: 1, angular_velocity_max: 2}
tool_frame: tcp
flange_frame: flange
