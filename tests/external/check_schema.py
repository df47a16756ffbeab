#!/usr/bin/python3
"""Validates a recorded pipe session (JSON lines {"from": "runner"|"process", "message": ...})
against docs/protocol/external-v1.schema.json; prints the message types seen, exit 1 on a mismatch."""
import json, sys
import jsonschema

schema = json.load(open(sys.argv[1]))
validator = jsonschema.Draft202012Validator(schema)
seen = set()
for n, line in enumerate(open(sys.argv[2]), 1):
    rec = json.loads(line)
    part = "runner_message" if rec["from"] == "runner" else "process_message"
    sub = dict(schema, **{"$ref": "#/$defs/" + part})
    sub.pop("oneOf")
    errors = list(jsonschema.Draft202012Validator(sub).iter_errors(rec["message"]))
    if errors:
        print(f"line {n} ({part}): {errors[0].message}", file=sys.stderr)
        sys.exit(1)
    seen.add(rec["message"].get("type", next(iter(rec["message"]))))
print(" ".join(sorted(seen)))
