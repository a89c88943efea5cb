<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.065 0.065 0.371" xyz="0.554 0.046 0.186"/>
  <box name="block" size="0.084 0.084 0.403" xyz="0.532 0.186 0.201"/>
</scene>
