"""Python values to plain JSON-able ones (numpy arrays and scalars to lists and numbers)."""


def plain(value):
    """`value` with numpy arrays and scalars turned into lists and Python numbers, recursively."""
    if hasattr(value, "tolist") and callable(value.tolist):
        return value.tolist()
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value
