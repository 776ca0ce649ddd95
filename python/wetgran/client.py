"""wetgran.Client: the daemon's HTTP API (docs/api.md) from Python, standard library only."""

import io
import json
import re
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

from .errors import ApiError

_RUN_ID = re.compile(r"^[0-9a-f]{16}$")
_FINAL_STATES = ("done", "failed", "cancelled")
# The states a study ends in (docs/api.md, Studies); "running" is the only other one.
STUDY_END_STATES = ("met", "budget_spent", "out_of_reach", "model_rejected", "cancelled")


def _query_value(value):
    """A query-string value as the API reads it: booleans as true/false, numbers in Python's shortest
    round-trip form (the API's filters match exactly)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _num(v):
    """A number for a progress line: 4 significant digits, "-" for none."""
    return "-" if v is None else "%.4g" % v


def _query(params):
    """The query string of the parameters that are not None ('' when none)."""
    items = [(k, _query_value(v)) for k, v in params.items() if v is not None]
    return "?" + urllib.parse.urlencode(items) if items else ""


class Client:
    """A client of one wgserverd.

    Args:
        url: the daemon's base URL, e.g. "http://127.0.0.1:8080" (a path prefix is kept).
        token: the bearer token (the daemon's --token-file), sent on every request when given; the daemon needs
            it for submissions when it was started with one.
        timeout: seconds to wait for each answer.

    Every method raises wetgran.ApiError for a 4xx/5xx answer (with .status and .problem, the API's error
    document) and urllib.error.URLError when the daemon cannot be reached.
    """

    def __init__(self, url, token=None, timeout=60.0):
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout

    # --- HTTP ---

    def _open(self, method, path, params=None, body=None, headers=None):
        """The open response of a request (a file-like object); raises ApiError on 4xx/5xx."""
        h = {"Accept": "application/json, application/problem+json", "User-Agent": "wetgran-python"}
        if self.token:
            h["Authorization"] = "Bearer " + self.token
        data = None
        if body is not None:
            data = json.dumps(body).encode("utf-8")
            h["Content-Type"] = "application/json"
        h.update(headers or {})
        req = urllib.request.Request(self.url + path + _query(params or {}), data=data, headers=h, method=method)
        try:
            return urllib.request.urlopen(req, timeout=self.timeout)
        except urllib.error.HTTPError as e:
            text = e.read().decode("utf-8", "replace")
            try:
                problem = json.loads(text)
            except ValueError:
                problem = None
            if not isinstance(problem, dict):
                problem = {"status": e.code, "title": "HTTP %d" % e.code, "detail": text[:300]}
            raise ApiError(e.code, problem) from None

    def _json(self, method, path, params=None, body=None, headers=None):
        with self._open(method, path, params, body, headers) as r:
            return json.loads(r.read().decode("utf-8"))

    # --- the service ---

    def health(self):
        """GET /v1/health: status, versions, executor, run counts per state."""
        return self._json("GET", "/v1/health")

    # --- runs and sweeps ---

    def submit(self, **params):
        """POST /v1/runs: one run of the given run parameters (docs/result-format.md; `priority` too).
        Returns the run record; an identical earlier run is returned as it is ("deduplicated": true)."""
        return self._json("POST", "/v1/runs", body=params)

    def sweep(self, idempotency_key=None, **grid):
        """POST /v1/sweeps: every combination of the grid (each run parameter a value or a list; `seeds` a
        count or a list). Returns the sweep document with its run records. With idempotency_key, posting the
        same sweep again returns the first one."""
        headers = {"Idempotency-Key": idempotency_key} if idempotency_key else None
        return self._json("POST", "/v1/sweeps", body=grid, headers=headers)

    def extend(self, id, strain=None, time=None, priority=None):
        """POST /v1/runs/{id}/extend: the run that continues done run `id` to `strain` (a cosine run: `time`)
        with its snapshot spacing (docs/api.md, Extending a run). Returns the child's run record; an existing run
        with the child's parameters is returned as it is ("reused": true)."""
        body = {k: v for k, v in (("strain", strain), ("time", time), ("priority", priority)) if v is not None}
        return self._json("POST", "/v1/runs/" + urllib.parse.quote(id, safe="") + "/extend", body=body)

    def run(self, id):
        """GET /v1/runs/{id}: the run record (state, progress, params, timings)."""
        return self._json("GET", "/v1/runs/" + urllib.parse.quote(id, safe=""))

    def result(self, id):
        """GET /v1/runs/{id}/result: the whole result document of a done run."""
        return self._json("GET", "/v1/runs/" + urllib.parse.quote(id, safe="") + "/result")

    def runs(self, limit=None, cursor=None, **filters):
        """GET /v1/runs: {"runs": [...], "next_cursor"} in submission order; run filters as keywords (state,
        protocol, phi, eps, L, shear_rate, sweep, ... as GET /v1/runs takes them), limit 1..1000 (default 100).
        Pass next_cursor back as cursor for the next page."""
        return self._json("GET", "/v1/runs", dict(limit=limit, cursor=cursor, **filters))

    def cancel(self, id):
        """DELETE /v1/runs/{id}: a queued or running run becomes cancelled. Returns its run record; an ApiError
        with status 409 when it has already ended, 404 for an unknown id."""
        return self._json("DELETE", "/v1/runs/" + urllib.parse.quote(id, safe=""))

    def retry(self, id):
        """POST /v1/runs/{id}/retry: a failed or cancelled run is queued again (from its checkpoint, if any).
        Returns its run record; an ApiError with status 409 for a run in another state."""
        return self._json("POST", "/v1/runs/" + urllib.parse.quote(id, safe="") + "/retry")

    def sweeps(self, limit=None, cursor=None):
        """GET /v1/sweeps: {"sweeps": [...], "next_cursor"} in creation order, without their run records."""
        return self._json("GET", "/v1/sweeps", {"limit": limit, "cursor": cursor})

    def cancel_sweep(self, id):
        """DELETE /v1/sweeps/{id}: the sweep's queued and running runs are cancelled, its other runs left as they
        are. Returns {id, action: "cancel", changed, unchanged, runs: [ids changed]}."""
        return self._json("DELETE", "/v1/sweeps/" + urllib.parse.quote(id, safe=""))

    def retry_sweep(self, id):
        """POST /v1/sweeps/{id}/retry: the sweep's failed and cancelled runs are queued again. Returns
        {id, action: "retry", changed, unchanged, runs: [ids changed]}."""
        return self._json("POST", "/v1/sweeps/" + urllib.parse.quote(id, safe="") + "/retry")

    def sweep_status(self, id, runs=True):
        """GET /v1/sweeps/{id}: counts per state, total, finished, progress and (with runs) the run records."""
        return self._json("GET", "/v1/sweeps/" + urllib.parse.quote(id, safe=""), {"runs": runs})

    def wait(self, ids_or_sweep, progress=True, timeout=None, poll=1.0):
        """Waits until a sweep, or every run of a list, has finished (done, failed or cancelled).

        Args:
            ids_or_sweep: a sweep id ("s3"), a run id, or a list of run ids.
            progress: keep a one-line progress report on stderr.
            timeout: seconds to wait at most (None: no limit); raises TimeoutError when they pass.
            poll: seconds between polls.

        Returns the sweep document (a sweep) or the list of run records (runs), as they are at the end.
        """
        sweep = isinstance(ids_or_sweep, str) and not _RUN_ID.match(ids_or_sweep)
        ids = [ids_or_sweep] if isinstance(ids_or_sweep, str) else list(ids_or_sweep)
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            if sweep:
                doc = self.sweep_status(ids[0], runs=False)
                counts, total, finished = doc["counts"], doc["total"], doc["finished"]
            else:
                doc = [self.run(i) for i in ids]
                counts = {}
                for r in doc:
                    counts[r["state"]] = counts.get(r["state"], 0) + 1
                total = len(doc)
                finished = all(r["state"] in _FINAL_STATES for r in doc)
            if progress:
                line = "%d/%d done, %d failed, %d cancelled, %d running, %d queued" % (
                    counts.get("done", 0), total, counts.get("failed", 0), counts.get("cancelled", 0),
                    counts.get("running", 0), counts.get("queued", 0))
                sys.stderr.write("\r" + line + ("\n" if finished else ""))
                sys.stderr.flush()
            if finished:
                return self.sweep_status(ids[0]) if sweep else doc
            if deadline is not None and time.monotonic() >= deadline:
                if progress:
                    sys.stderr.write("\n")
                raise TimeoutError("%s not finished after %g s" % (ids_or_sweep, timeout))
            time.sleep(poll)

    # --- studies ---

    def study(self, point, target, budget, design=None, analysis=None, priority=None):
        """POST /v1/studies: sigma_a at one point to a target error within a CPU budget; the daemon chooses the
        runs (docs/analysis.md, Studies). Returns the study document (state "running", the starting runs).

        Args:
            point: dict of phi, eps, L and the shear protocol's fixed run options (strain, strain_skip,
                snapshots, ...); no shear_rate or seed.
            target: either a number, the error relative to |sigma_a| ({"sigma_a_rel_err": target}), or a dict
                with exactly one of sigma_a_rel_err (0, 1] and sigma_a_abs_err (0, 1000] (F_c/D).
            budget: CPU seconds, (0, 1e8] (a number, or {"cpu_seconds": ...}).
            design: optional {"shear_rates": [...], "seeds_per_rate": n}, the starting design.
            analysis: optional analysis options (filter, threshold, window).
            priority: optional run priority.

        The daemon's checks name the field at fault (ApiError.field, e.g. "point.strain", "target").
        """
        body = {"point": point,
                "target": target if isinstance(target, dict) else {"sigma_a_rel_err": target},
                "budget": budget if isinstance(budget, dict) else {"cpu_seconds": budget}}
        if design is not None:
            body["design"] = design
        if analysis is not None:
            body["analysis"] = analysis
        if priority is not None:
            body["priority"] = priority
        return self._json("POST", "/v1/studies", body=body)

    def critical_force_study(self, point, budget, target_width=None, design=None, priority=None):
        """POST /v1/studies with kind critical_force: the bracket of F_c at one point within a CPU budget; the
        daemon plans a range ramp, held runs bisecting the force, seeds at the bracket's ends and longer holds
        by extension (docs/analysis.md, Critical-force studies). Returns the study document.

        Args:
            point: dict of phi, eps, L and the cosine protocol's fixed run options (snapshots, arrest_window,
                ...); no seed, force or time fields.
            budget: CPU seconds, (0, 1e8] (a number, or {"cpu_seconds": ...}).
            target_width: optional relative width of the bracket to reach, (0, 1] (default 0.1).
            design: optional {"seeds", "first_seed", "ramp_force_start", "ramp_time", "hold_time",
                "hold_ramp_time"}.
            priority: optional run priority.

        The daemon's checks name the field at fault (ApiError.field, e.g. "design.hold_time").
        """
        body = {"kind": "critical_force", "point": point,
                "budget": budget if isinstance(budget, dict) else {"cpu_seconds": budget}}
        if target_width is not None:
            body["target"] = {"bracket_rel_width": target_width}
        if design is not None:
            body["design"] = design
        if priority is not None:
            body["priority"] = priority
        return self._json("POST", "/v1/studies", body=body)

    def study_status(self, id):
        """GET /v1/studies/{id}: kind, state, reason, cpu_spent, decisions, history, counts and runs; a sigma_a
        study's sigma_a, sigma_a_err, target_err, projected_cpu_to_target, a critical-force study's F_c,
        F_c_err, bracket, hold, converged_hold and forces (the survival curves)."""
        return self._json("GET", "/v1/studies/" + urllib.parse.quote(id, safe=""))

    def studies(self, limit=None, cursor=None):
        """GET /v1/studies: {"studies": [...], "next_cursor"} in creation order, without runs."""
        return self._json("GET", "/v1/studies", {"limit": limit, "cursor": cursor})

    def cancel_study(self, id):
        """DELETE /v1/studies/{id}: the study becomes cancelled, and its queued and running runs that no sweep
        and no other study has are cancelled. Returns {id, action, changed, unchanged, shared, runs}; an
        ApiError with status 409 when the study has already ended, 404 for an unknown id."""
        return self._json("DELETE", "/v1/studies/" + urllib.parse.quote(id, safe=""))

    def wait_study(self, id, progress=True, timeout=None, poll=1.0):
        """Waits until a study has ended (any of STUDY_END_STATES).

        Args:
            id: the study id.
            progress: keep a one-line report on stderr (state, sigma_a +- err against the target, CPU spent).
            timeout: seconds to wait at most (None: no limit); raises TimeoutError when they pass.
            poll: seconds between polls.

        Returns the study document at the end.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            doc = self.study_status(id)
            ended = doc["state"] in STUDY_END_STATES
            if progress:
                if doc.get("kind") == "critical_force":
                    bracket = doc.get("bracket") or {}
                    value = "F_c %s +- %s, bracket [%s, %s] at hold %s" % (
                        _num(doc.get("F_c")), _num(doc.get("F_c_err")), _num(bracket.get("lo")),
                        _num(bracket.get("hi")), _num(doc.get("hold")))
                else:
                    value = "sigma_a %s +- %s (target %s)" % (
                        _num(doc.get("sigma_a")), _num(doc.get("sigma_a_err")), _num(doc.get("target_err")))
                line = "%s: %s, CPU %.3g of %.3g s, %d runs done" % (
                    doc["state"], value, doc.get("cpu_spent") or 0.0, doc.get("budget_cpu_seconds") or 0.0,
                    (doc.get("counts") or {}).get("done", 0))
                sys.stderr.write("\r" + line + ("\n" if ended else ""))
                sys.stderr.flush()
            if ended:
                return doc
            if deadline is not None and time.monotonic() >= deadline:
                if progress:
                    sys.stderr.write("\n")
                raise TimeoutError("study %s still running after %g s" % (id, timeout))
            time.sleep(poll)

    # --- analysis ---

    def fit(self, phi, eps, L, **analysis):
        """GET /v1/fits at one point: sigma_a with its errors, the flow-curve fits, the theory. Analysis
        options (docs/analysis.md): filter, threshold, window, bootstrap, skip_sparse, mix_options (pool every
        set of protocol options, not only the most common); and the run filters (sweep, study, strain, ...)."""
        return self._json("GET", "/v1/fits", dict(phi=phi, eps=eps, L=L, **analysis))

    def bands(self, eps, L, phi=None, **analysis):
        """GET /v1/shear-bands at (eps, L[, phi]); analysis options filter, threshold, window, mix_options, and
        the run filters."""
        return self._json("GET", "/v1/shear-bands", dict(eps=eps, L=L, phi=phi, **analysis))

    def critical_forces(self, phi=None, eps=None, L=None, **filters):
        """GET /v1/critical-forces: {"points": [...]}, the critical-force document of each (phi, eps, L) of the
        done cosine runs (F_c, F_c_err, nu_cosine, nu_theory, nu_shear, ratio, ramps, fixed_force, warnings);
        each given parameter selects, a parameter left out takes every value. **filters: the run filters
        (sweep, study, the protocol options; docs/api.md, Run filters)."""
        return self._json("GET", "/v1/critical-forces", dict(phi=phi, eps=eps, L=L, **filters))

    def universality(self, L=None, **filters):
        """GET /v1/universality: every point with a critical force (of box size L, or every L) and the theory's
        B fitted to them (B, B_err, chi2_dof, points_used, B_paper, warnings); B is None without points.
        **filters: the run filters (sweep, study, the protocol options)."""
        return self._json("GET", "/v1/universality", dict(L=L, **filters))

    def stress_flow(self, phi, eps, L, **filters):
        """GET /v1/stress-flow: the flow curve under stress control of one point (docs/analysis.md, Stress runs):
        from_rest and after_flow, the levels by held stress (shear_rate, shear_rate_err, flowing, arrested
        runs), sigma_y and sigma_a_stress as {below, above} brackets, their ratio, and shear_fit, the
        rate-controlled Fit document of the point's shear runs (None without). A point without stress runs is
        an ApiError 404. **filters: the run filters (sweep, study, the protocol options)."""
        return self._json("GET", "/v1/stress-flow", dict(phi=phi, eps=eps, L=L, **filters))

    def export(self, sweep=None, per="snapshot", as_frame=False, **filters):
        """GET /v1/export: the tidy table of the done runs of a sweep or of the run filters (docs/api.md, Export).

        Args:
            sweep: a sweep id; None: the runs the filters select (all done runs without filters).
            per: "snapshot" (a row per snapshot, with `accepted` and `max_deviation` for shear runs) or "run".
            as_frame: a pandas DataFrame instead of a list of dicts (needs pandas).
            **filters: run filters (protocol, phi, eps, L, shear_rate, state, study, the protocol options),
                run (one run's id), stripe_profiles (True: the stripe profiles per snapshot) and analysis options
                (filter, threshold, window, ...) as GET /v1/export takes them.

        Returns a list of dicts in the API's column order (None where a value is absent), or a DataFrame.
        """
        params = dict(sweep=sweep, per=per, **filters)
        if as_frame:
            try:
                import pandas
            except ImportError:
                raise ImportError("wetgran.Client.export(as_frame=True) needs pandas (Debian: apt-get install "
                                  "python3-pandas; or pip install pandas); without it, export() returns a list "
                                  "of dicts") from None
            params["format"] = "csv"
            with self._open("GET", "/v1/export", params) as r:
                text = io.TextIOWrapper(r, encoding="utf-8", newline="")
                ids = {name: str for name in ("run_id", "sweep_id", "parent", "superseded_by")}
                return pandas.read_csv(text, dtype=ids, float_precision="round_trip")
        params["format"] = "jsonl"
        rows = []
        with self._open("GET", "/v1/export", params) as r:
            for line in r:
                if line.strip():
                    rows.append(json.loads(line))
        return rows

    def export_metadata(self, sweep=None, per="snapshot", **filters):
        """GET /v1/export?format=json-meta: what selected the rows of that export and decided `accepted`
        (acceptance: mode, threshold, window) and its columns with units (docs/api.md, Export)."""
        return self._json("GET", "/v1/export", dict(sweep=sweep, per=per, format="json-meta", **filters))

    def export_columns(self, protocol="shear", per="snapshot", stripe_profiles=False):
        """GET /v1/export/columns: [{name, unit, description}] of an export, in its column order."""
        return self._json("GET", "/v1/export/columns", dict(protocol=protocol, per=per,
                                                             stripe_profiles=stripe_profiles))["columns"]
