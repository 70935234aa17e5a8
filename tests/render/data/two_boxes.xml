<!-- A red and a blue box on a grey floor, lit from above: enough to test what a snapshot shows. -->
<mujoco model="two_boxes">
  <visual><global offwidth="320" offheight="240"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="red" pos="0 -0.3 0.1"><freejoint/><geom type="box" size="0.1 0.1 0.1" rgba="1 0 0 1"/></body>
    <body name="blue" pos="0 0.3 0.1"><freejoint/><geom type="box" size="0.1 0.1 0.1" rgba="0 0 1 1"/></body>
  </worldbody>
</mujoco>
