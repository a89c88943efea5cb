<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.072 0.072 0.307" xyz="0.406 -0.391 0.153"/>
  <box name="block" size="0.137 0.137 0.453" xyz="0.340 -0.529 0.226"/>
</scene>
