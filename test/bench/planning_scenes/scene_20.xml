<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.075 0.075 0.789" xyz="0.496 -0.304 0.395"/>
</scene>
