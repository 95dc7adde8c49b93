#!/usr/bin/env python3
"""Validates JSON files against a JSON Schema (draft 2020-12) with an independent validator.

    validate_json_schema.py SCHEMA.json [INSTANCE.json ...]

Checks that SCHEMA is valid JSON and a valid draft 2020-12 schema, then validates each
INSTANCE. Exit status 0 iff the schema and every instance are valid; 1 when one is not (one
line per invalid file, with its first error); 2 for bad usage. The tests of finemotion's
published schemas (tests/control/plan_schema_test.cc) run it as a subprocess, so that the
schemas are checked by Python's jsonschema (Debian's python3-jsonschema), not by our code.

Files are read as strictly as finemotion's readers read them: a key given twice in one
object, NaN, Infinity, or a number that overflows to infinity (1e999, or a whole number of
400 digits) makes the file invalid. JSON Schema cannot say these (its data model has no
duplicate keys and no infinities), so they are checked here, at the JSON level.
"""

import json
import math
import sys

import jsonschema


class StrictJsonError(ValueError):
    pass


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise StrictJsonError(f"duplicate key {key!r}")
        out[key] = value
    return out


def _finite_float(text):
    value = float(text)
    if not math.isfinite(value):
        raise StrictJsonError(f"number {text} is not finite")
    return value


def _finite_int(text):
    value = int(text)
    try:
        float(value)  # a whole number beyond a double's range is read as infinity in C++
    except OverflowError:
        raise StrictJsonError(f"number {text[:20]}... is not finite") from None
    return value


def _no_constant(name):
    raise StrictJsonError(f"{name} is not JSON")


def load_strict(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f, object_pairs_hook=_no_duplicates, parse_float=_finite_float,
                         parse_int=_finite_int, parse_constant=_no_constant)


def first_error(validator, instance):
    error = jsonschema.exceptions.best_match(validator.iter_errors(instance))
    if error is None:
        return None
    where = "/" + "/".join(str(p) for p in error.absolute_path)
    return f"at {where}: {error.message}"


def main(argv):
    if len(argv) < 2:
        print("usage: validate_json_schema.py SCHEMA.json [INSTANCE.json ...]", file=sys.stderr)
        return 2
    schema_path, instance_paths = argv[1], argv[2:]
    try:
        schema = load_strict(schema_path)
        jsonschema.Draft202012Validator.check_schema(schema)
    except (OSError, ValueError) as e:
        print(f"{schema_path}: not a JSON file: {e}")
        return 1
    except jsonschema.exceptions.SchemaError as e:
        print(f"{schema_path}: not a valid draft 2020-12 schema: {e.message}")
        return 1
    validator = jsonschema.Draft202012Validator(schema)
    invalid = 0
    for path in instance_paths:
        try:
            instance = load_strict(path)
        except (OSError, ValueError) as e:
            print(f"{path}: invalid: not a JSON file: {e}")
            invalid += 1
            continue
        error = first_error(validator, instance)
        if error is not None:
            print(f"{path}: invalid: {error}")
            invalid += 1
    return 1 if invalid else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
