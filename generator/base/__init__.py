"""Stage-independent helpers: diagnostics (file:line:col messages and severities), literals
of the generated languages, naming (identifiers, class names, header guards) and resources (where
the tool's data and caches live).

May use: nothing else of generator.
"""
