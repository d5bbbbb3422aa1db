"""Stage-independent helpers: diagnostics (file:line:col messages and severities), errors
(the one exception base, and what a usage error is), literals
of the generated languages, naming (identifiers, class names, header guards), resources (where
the tool's data and caches live), recent (the bounded map of what a run keeps of what
variants share) and hash_memo (file digests kept between runs by their stat).

May use: nothing else of generator.
"""
