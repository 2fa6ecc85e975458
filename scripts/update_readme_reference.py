#!/usr/bin/env python3
"""Replace the key reference block of README.md (the code block after "The full key reference") with the output
of `sphRun --help-case`, so the README cannot drift from the schema.

    scripts/update_readme_reference.py [build/bin/sphRun]
"""
import pathlib, subprocess, sys

root = pathlib.Path(__file__).resolve().parent.parent
sphrun = sys.argv[1] if len(sys.argv) > 1 else str(root / "build" / "bin" / "sphRun")
text = subprocess.run([sphrun, "--help-case"], check=True, capture_output=True, text=True).stdout
body = text.split("\n", 2)[2] if text.startswith("Case files") else text  # drop the heading line and blank line
readme = root / "README.md"
s = readme.read_text()
anchor = s.index("The full key reference")
start = s.index("```\n", anchor) + 4
end = s.index("```\n", start)
readme.write_text(s[:start] + body.rstrip("\n") + "\n" + s[end:])
print(f"README.md: key reference replaced ({len(body.splitlines())} lines)")
