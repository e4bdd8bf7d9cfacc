#!/usr/bin/env python3
"""A trivial model (y = 2 x) speaking casebook's user-solver protocol 1.
With --once it answers a single request and exits: a process per case, as
Dakota's fork interface or OpenMDAO's ExternalCodeComp run a model."""
import json
import sys

if "--once" not in sys.argv:
    print(json.dumps({"casebook_protocol": 1}), flush=True)
for line in sys.stdin:
    r = json.loads(line)
    print(json.dumps({"id": r["id"], "outputs": {"y": 2.0 * r["inputs"]["x"]}}), flush=True)
    if "--once" in sys.argv:
        break
