<?xml version="1.0"?>
<!-- Not well-formed: <link name="base_link"> is never closed. -->
<robot name="broken">
  <link name="base_link">
  <link name="l1"/>
</robot>
