<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.087 0.087 0.433" xyz="0.008 0.492 0.217"/>
  <box name="block" size="0.116 0.116 0.418" xyz="0.118 0.453 0.209"/>
</scene>
