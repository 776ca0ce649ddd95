"""The uniform-shear filter of SPEC §3, re-stated for the study tables (the service's own is in
common/src/analysis/filter.cpp; this copy only tabulates both readings side by side from raw results)."""


def rejected_fraction(result, mode, threshold=0.3, window=False):
    L = result["params"]["L"]
    gd = result["params"]["shear_rate"]
    snaps = result["snapshots"]
    rej = 0
    for s in snaps:
        v = s["window"]["v_y"] if window else s["stripes"]["v_y"]
        bad = False
        for k in range(10):
            w = gd * ((k + 0.5) * L / 10 - L / 2)
            ref = abs(w) if mode == "local" else gd * L / 2
            if abs(v[k] - w) > threshold * ref:
                bad = True
                break
        rej += bad
    return rej / len(snaps) if snaps else 0.0
