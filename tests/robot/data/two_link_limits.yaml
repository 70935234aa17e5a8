# Limits of the test arm two_link.urdf (made-up values).
joints: [shoulder, elbow]
dq_max: [1.0, 1.0]
ddq_max: [5.0, 5.0]
dddq_max: [100.0, 100.0]
tau_max: [10.0, 10.0]
dtau_max: [100.0, 100.0]
