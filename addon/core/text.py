"""Short text for reports: name lists that stay one line however many names there are."""


def some_names(names, shown: int = 3) -> str:
    """The first `shown` names, comma-separated, and how many more ('' for none); the records keep
    every name."""
    names = list(names)
    return ", ".join(names[:shown]) + (f", ... ({len(names) - shown} more)" if len(names) > shown else "")
