<?xml version="1.0"?>
<!-- The shipped scene: the surface the arm stands on, the half-space z < 0 of the base frame.
     Add the obstacles of your cell here, or in a copy named by the Scene property of
     plugins/fcl_collision.xml (format: docs/collision.md). -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
</scene>
