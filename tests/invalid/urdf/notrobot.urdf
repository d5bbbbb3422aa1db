<?xml version="1.0"?>
<!-- Well-formed XML, but the root element is not <robot>. -->
<model name="x"><link name="base_link"/></model>
