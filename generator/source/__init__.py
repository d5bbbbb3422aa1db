"""Stage 1 — the inputs, read with their source positions: robot.yaml with line/column
marks (load), its JSON Schema (schema, schema_doc; schema_verdicts keeps the values found
valid), the URDF expanded with xacro and parsed (urdf, urdf_xml, urdf_values, urdf_location;
urdf_elements keeps its top-level elements across URDFs; urdf_canonical writes its canonical
text; urdf_prune keeps the links no kinematics needs out of Pinocchio's model) and the meshes
it names (meshes).

May use: generator.base.
"""
