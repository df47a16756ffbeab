#!/usr/bin/python3
"""Schema and C++ checks must not drift. Reads JSON lines {"label", "doc", "cpp"} where cpp is
"accepted" (areabench loaded it) or "refused" (exit 2), and checks every document the C++ side
accepts against instances/instance.schema.json: the schema may be weaker than the C++ checks
(cross-field rules, derived-count limits), never stricter, and the C++ side must refuse whatever the
schema refuses. Usage: schema_agreement.py SCHEMA VERDICTS.jsonl; exit 1 listing disagreements."""
import json
import sys

import jsonschema


def main():
    schema = json.load(open(sys.argv[1]))
    v = jsonschema.Draft202012Validator(schema)
    bad = 0
    n = 0
    for line in open(sys.argv[2]):
        rec = json.loads(line)
        n += 1
        errs = list(v.iter_errors(rec["doc"]))
        if rec["cpp"] == "accepted" and errs:
            bad += 1
            print(f"{rec['label']}: accepted by areabench but refused by the schema: "
                  f"{'/'.join(map(str, errs[0].path))}: {errs[0].message}")
    print(f"{n} documents checked, {bad} disagreements")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
