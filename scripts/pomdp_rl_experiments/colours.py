"""Colours for figures with many series, no two alike (matplotlib's own cycle repeats after 10)."""

from matplotlib import colormaps


def distinct_colours(n):
    """n RGBA colours, all different: tab10 up to 10 series, tab20 up to 20, then tab20, tab20b and
    tab20c one after the other (60), and beyond that n evenly spaced colours of turbo."""
    if n <= 10:
        return [colormaps["tab10"](i) for i in range(n)]
    if n <= 20:
        return [colormaps["tab20"](i) for i in range(n)]
    if n <= 60:
        return [colormaps[name](i) for name in ("tab20", "tab20b", "tab20c") for i in range(20)][:n]
    return [colormaps["turbo"](i / (n - 1)) for i in range(n)]
