"""The error an API answer becomes."""


class ApiError(Exception):
    """A 4xx or 5xx answer of the API.

    Attributes:
        status: the HTTP status (int).
        problem: the API's error document (RFC 9457 problem+json: type, title, status, detail, field, allowed),
            as a dict; for a body that is not one, a stand-in with the status, a title and the start of the body.
    """

    def __init__(self, status, problem):
        self.status = status
        self.problem = problem
        text = "HTTP %d: %s" % (status, problem.get("detail") or problem.get("title") or "error")
        if problem.get("field"):
            text += " (field %s" % problem["field"]
            if problem.get("allowed"):
                text += "; allowed: %s" % problem["allowed"]
            text += ")"
        super().__init__(text)

    @property
    def field(self):
        """The request field at fault, or None."""
        return self.problem.get("field")

    @property
    def allowed(self):
        """What the field allows, or None."""
        return self.problem.get("allowed")
