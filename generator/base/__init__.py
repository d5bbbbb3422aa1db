"""Stage-independent helpers: diagnostics (file:line:col messages and severities), errors
(the one exception base, and what a usage error is), literals
of the generated languages, naming (identifiers, class names, header guards), resources (where
the tool's data and caches live) and memo (a bounded in-process memo, for what the next robots
of a run reuse).

May use: nothing else of generator.
"""
