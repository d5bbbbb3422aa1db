"""Stage-independent helpers: diagnostics (file:line:col messages and severities), errors
(the one exception base, and what a usage error is), literals
of the generated languages, naming (identifiers, class names, header guards) and resources (where
the tool's data and caches live).

May use: nothing else of generator.
"""
