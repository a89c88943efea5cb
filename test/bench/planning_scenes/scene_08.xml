<?xml version="1.0"?>
<!-- Written by make_scenes.py: a planning benchmark scene. -->
<scene>
  <halfspace name="table" normal="0 0 1" offset="0"/>
  <box name="post" size="0.109 0.109 0.386" xyz="0.536 0.410 0.193"/>
  <box name="block" size="0.078 0.078 0.323" xyz="0.622 0.075 0.162"/>
</scene>
