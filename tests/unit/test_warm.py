"""pipeline.warm(): what a forked worker inherits instead of loading it for its first robot."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# In a fresh interpreter (this one has imported everything already): warm, then forbid the
# template loader from reading any file, and describe and render a robot.
PROBE = textwrap.dedent("""
    import sys
    from pathlib import Path
    from generator import pipeline
    from generator.render.environment import environment

    heavy = ("casadi", "pinocchio", "jinja2", "jsonschema")
    pipeline.warm()
    after = [m for m in heavy if m in sys.modules]
    loads = []

    def refuse(env, name):
        loads.append(name)
        raise RuntimeError(name)

    environment().loader.get_source = refuse
    result, made = pipeline.describe_and_render(pipeline.resolve_description(Path(sys.argv[1])))
    print(after, loads, result.ok, made is not None)
""")


def test_after_warm_rendering_a_robot_loads_no_template_and_no_heavy_module() -> None:
    proc = subprocess.run([sys.executable, "-c", PROBE, str(ROOT / "robots" / "omnicar")],
                          capture_output=True, text=True, check=False, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split("\n")[0] == (
        "['casadi', 'pinocchio', 'jinja2', 'jsonschema'] [] True True")
