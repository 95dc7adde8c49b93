#!/usr/bin/env python3
"""Validates documents against a JSON Schema (draft 2020-12) with Python's jsonschema.

Usage: validate_json_schema.py SCHEMA.json DOCUMENT...

An independent validator for the schemas finemotion writes (io/task_schema.h). Each DOCUMENT
is read as YAML (yaml.safe_load; JSON is YAML), which is the YAML-to-JSON conversion the task
file's schema describes. Prints one line per document, "valid PATH" or "invalid PATH: REASON",
and exits 0 if every document is valid, 1 if one is not, 2 if the schema itself is not a valid
draft 2020-12 schema or a file cannot be read.
"""

import json
import sys

import jsonschema
import yaml


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as stream:
            schema = json.load(stream)
        jsonschema.Draft202012Validator.check_schema(schema)
    except (OSError, ValueError, jsonschema.SchemaError) as error:
        print(f"bad schema {argv[1]}: {error}", file=sys.stderr)
        return 2
    # Checks "format" too, though the task schema uses none.
    validator = jsonschema.Draft202012Validator(
        schema, format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER)
    status = 0
    for path in argv[2:]:
        try:
            with open(path, encoding="utf-8") as stream:
                document = yaml.safe_load(stream)
        except (OSError, yaml.YAMLError) as error:
            print(f"cannot read {path}: {error}", file=sys.stderr)
            return 2
        error = jsonschema.exceptions.best_match(validator.iter_errors(document))
        if error is None:
            print(f"valid {path}")
        else:
            where = "/".join(str(part) for part in error.absolute_path) or "(top)"
            message = " ".join(error.message.split())
            print(f"invalid {path}: {where}: {message}")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
