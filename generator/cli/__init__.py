"""The `mulinex-gen` command line: argument parsing and exit codes (main), one function per
command (commands), the console (console) and the kinematics report (report).

May use: every other part of generator.
"""
