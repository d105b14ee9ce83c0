"""Argument types shared by the verbs (argparse ``type=`` callables)."""

from __future__ import annotations


def comma_list(text: str) -> list[str]:
    """``a, b,c`` as ``["a", "b", "c"]``: items stripped, empty ones dropped."""
    return [item.strip() for item in text.split(",") if item.strip()]
