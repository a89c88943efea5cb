<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.087 0.087 0.343" xyz="0.407 -0.399 0.172"/>
</scene>
