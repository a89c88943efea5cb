<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.118 0.118 0.269" xyz="0.389 0.307 0.135"/>
</scene>
