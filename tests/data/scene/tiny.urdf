<?xml version="1.0"?>
<!-- A one-link robot for the scene loader's tests: they need a URDF file that exists. -->
<robot name="tiny">
  <link name="base"/>
</robot>
