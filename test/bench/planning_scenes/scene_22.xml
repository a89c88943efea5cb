<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.131 0.131 0.223" xyz="0.387 -0.041 0.112"/>
  <box name="block" size="0.085 0.085 0.303" xyz="0.379 -0.180 0.151"/>
</scene>
