#!/usr/bin/python3
"""Validates instance files against instances/instance.schema.json (comments stripped), and
checks that the schema rejects a few mutated files. Usage: check_schema.py SCHEMA FILE..."""
import json
import sys

import jsonschema


def strip_comments(text):
    out, i, n, in_str = [], 0, len(text), False
    while i < n:
        c = text[i]
        if in_str:
            out.append(c)
            if c == "\\":
                out.append(text[i + 1])
                i += 1
            elif c == '"':
                in_str = False
        elif c == '"':
            in_str = True
            out.append(c)
        elif text.startswith("//", i):
            while i < n and text[i] != "\n":
                i += 1
            continue
        elif text.startswith("/*", i):
            i = text.index("*/", i) + 2
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


def main():
    schema = json.load(open(sys.argv[1]))
    v = jsonschema.Draft202012Validator(schema)
    bad = 0
    for f in sys.argv[2:]:
        doc = json.loads(strip_comments(open(f).read()))
        errs = list(v.iter_errors(doc))
        for e in errs:
            print(f"{f}: {'/'.join(map(str, e.path))}: {e.message}")
        bad += bool(errs)
        # Mutations the schema must reject.
        for mut in ("typo", "negative", "missing"):
            m = json.loads(json.dumps(doc))
            if mut == "typo":
                m["svp"]["Lr"] = m["svp"].pop("Lr_m")
            elif mut == "negative":
                m["section"]["max_range_m"] = -1
            else:
                del m["auv"]["max_pitch_deg"]
            if v.is_valid(m):
                print(f"{f}: schema accepted the '{mut}' mutation")
                bad += 1
    print(f"{len(sys.argv) - 2} files checked, {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
