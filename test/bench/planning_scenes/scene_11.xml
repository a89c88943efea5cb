<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.062 0.062 0.351" xyz="0.261 -0.479 0.175"/>
</scene>
