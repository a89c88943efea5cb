<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.062 0.062 0.301" xyz="0.333 -0.257 0.151"/>
  <box name="block" size="0.085 0.085 0.295" xyz="0.383 -0.063 0.147"/>
</scene>
