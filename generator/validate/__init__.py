"""Stage 2 — semantic checks of a schema-valid description against its URDF (checks) and
of its hardware section against the rules of the plugin that reads the tag
(hardware_checks); each yields every diagnostic at the line of the offending value.

May use: generator.base, generator.source, generator.model.
"""
