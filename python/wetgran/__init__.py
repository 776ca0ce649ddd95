"""A small Python client of wgserverd, the wetgran simulation service (docs/client.md, Python).

    import wetgran
    c = wetgran.Client("http://127.0.0.1:8080")
    s = c.sweep(phi=0.78, eps=0.05, shear_rate=[0.01, 0.02, 0.04], seeds=4)
    c.wait(s["id"])
    rows = c.export(sweep=s["id"])              # a list of dicts, one per snapshot
    frame = c.export(sweep=s["id"], as_frame=True)  # a pandas DataFrame (pandas optional)

Standard library only (urllib, json); pandas only for as_frame=True.
"""

from .client import Client
from .errors import ApiError

__all__ = ["Client", "ApiError"]
