#!/usr/bin/env python3
"""The answers the daemon sends, checked against the OpenAPI document it serves.

Runs server tests (test_server, a real wgserverd over loopback) with WETGRAN_RECORD_RESPONSES set, so that
their HTTP client writes every JSON answer to a directory (tests/server/test_support.cpp), then validates
each recorded body whose operation and status have a schema among the generated document components
(server/src/api/openapi_documents.h: GENERATED below, and the schemas that refer to them) with jsonschema,
against the document as the daemon served it to one of the tests (GET /v1/openapi.json: OPENAPI_JSON, which it
embeds, with the run-parameter schemas filled in). Fails when an answer does not match, or when no answer of a
checked component, or no served document, was recorded.

The stored example documents of tests/analysis/documents/ (DOCUMENTS_DIR), the stored daemon answers of
tests/analysis/data/reports.json (beside it) and those of tests/server/data/server_documents.json are validated
too.

usage: response_schemas.py TEST_SERVER OPENAPI_JSON GTEST_FILTER DOCUMENTS_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

GENERATED = ("CriticalForce", "StressFlowCurve", "Universality", "Fit", "FitList", "ShearBands", "PendingRuns",
             "OptionChoice", "Filter", "ForceSurvival", "CriticalEstimate", "CriticalAction", "Health", "ExportColumns",
             "ExportMetadata", "Study", "CriticalForceStudy", "Acceptance")


def stored_cases(documents):
    """(file, case name, document, component) of every stored document and daemon answer."""
    out = []
    for name, key, component in (("critical_force.json", "critical_force", "CriticalForce"),
                                 ("universality.json", "universality", "Universality")):
        with open(os.path.join(documents, name), encoding="utf-8") as f:
            out += [(name, c["name"], c[key], component) for c in json.load(f)["cases"]]
    with open(os.path.join(documents, "..", "data", "reports.json"), encoding="utf-8") as f:
        reports = json.load(f)
    out += [("reports.json", t["name"], t["answer"], "Fit") for t in reports["fit_tables"]]
    out += [("reports.json", b["name"], b["answer"], "ShearBands") for b in reports["bands"]]
    out.append(("reports.json", "fit_summary", reports["fit_summary"]["answers"], "FitList"))
    with open(os.path.join(documents, "critical_study.json"), encoding="utf-8") as f:
        critical = json.load(f)
    out += [("critical_study.json", f"estimates[{i}]", e, "CriticalEstimate") for i, e in enumerate(critical["estimates"])]
    out += [("critical_study.json", f"actions[{i}]", a, "CriticalAction") for i, a in enumerate(critical["actions"])]
    with open(os.path.join(documents, "..", "..", "server", "data", "server_documents.json"), encoding="utf-8") as f:
        answers = json.load(f)
    for key, component in (("sigma_a_study", "Study"), ("critical_study", "CriticalForceStudy"),
                           ("acceptance", "Acceptance"), ("health", "Health")):
        out += [("server_documents.json", c["name"], c["answer"], component) for c in answers[key]]
    return out


def refers_to_generated(schema, components, seen=()):
    """Whether `schema` is, or refers (through $ref) to, a generated component."""
    if isinstance(schema, dict):
        ref = schema.get("$ref", "")
        if ref.startswith("#/components/schemas/"):
            name = ref.rsplit("/", 1)[1]
            if name in GENERATED:
                return True
            if name in seen:
                return False
            return refers_to_generated(components.get(name, {}), components, seen + (name,))
        return any(refers_to_generated(v, components, seen) for v in schema.values())
    if isinstance(schema, list):
        return any(refers_to_generated(v, components, seen) for v in schema)
    return False


def operations(doc):
    """(method, compiled path pattern, operation) of every operation in the document."""
    out = []
    for path, item in doc["paths"].items():
        pattern = re.compile("^" + re.sub(r"\{[^/]+\}", "[^/]+", path) + "$")
        for method, op in item.items():
            if isinstance(op, dict) and "responses" in op:
                out.append((method.upper(), pattern, path, op))
    return out


def response_schema(op, status, content_type):
    responses = op["responses"]
    r = responses.get(str(status)) or responses.get("default")
    if not r:
        return None
    content = r.get("content", {})
    media = content_type.split(";")[0].strip()
    return (content.get(media) or {}).get("schema")


def main():
    test_server, openapi_path, gtest_filter, documents = sys.argv[1:5]
    with tempfile.TemporaryDirectory(prefix="wg-responses-") as recorded:
        env = dict(os.environ, WETGRAN_RECORD_RESPONSES=recorded)
        run = subprocess.run([test_server, "--gtest_filter=" + gtest_filter], env=env, capture_output=True, text=True)
        if run.returncode != 0:
            print(run.stdout[-4000:], run.stderr[-4000:])
            print("the server tests that record the answers failed")
            return 1
        records = []
        for name in sorted(os.listdir(recorded)):
            with open(os.path.join(recorded, name), encoding="utf-8") as f:
                records.append(json.load(f))
    served = [r for r in records if r["method"] == "GET" and r["target"] == "/v1/openapi.json" and r["status"] == 200]
    if not served:
        print("no answer of GET /v1/openapi.json was recorded: the tests run must include one that fetches it")
        return 1
    doc = served[0]["body"]
    components = doc["components"]["schemas"]
    ops = operations(doc)
    checked, failures = {}, []
    counts = {}
    for name, case, document, component in stored_cases(documents):
        root = dict(components[component], components=doc["components"])
        for e in list(jsonschema.Draft202012Validator(root).iter_errors(document))[:3]:
            failures.append(f'{name} case {case!r}: at /{"/".join(map(str, e.absolute_path))}: {e.message[:300]}')
        counts[(name, component)] = counts.get((name, component), 0) + 1
    for (name, component), n in sorted(counts.items()):
        print(f"{n:4d} stored documents of {name} against {component}")
    for r in records:
        path = r["target"].split("?", 1)[0]
        for method, pattern, template, op in ops:
            if method != r["method"] or not pattern.match(path):
                continue
            schema = response_schema(op, r["status"], r["content_type"])
            if schema is None or not refers_to_generated(schema, components):
                break
            # The $refs resolve against the root of the schema: the components travel with it.
            root = dict(schema, components=doc["components"])
            errors = list(jsonschema.Draft202012Validator(root).iter_errors(r["body"]))
            key = f'{r["method"]} {template} {r["status"]}'
            checked[key] = checked.get(key, 0) + 1
            for e in errors[:3]:
                where = "/".join(str(p) for p in e.absolute_path)
                failures.append(f'{r["method"]} {r["target"]} {r["status"]}: at /{where}: {e.message[:300]}')
            break
    for key, n in sorted(checked.items()):
        print(f"{n:4d} answers of {key}")
    if failures:
        print("\n".join(failures))
        print(f"{len(failures)} answers do not match the OpenAPI document")
        return 1
    if not checked:
        print("no recorded answer has a generated component's schema: nothing was checked")
        return 1
    print(f"{sum(checked.values())} answers of {len(checked)} operations match the served {openapi_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
