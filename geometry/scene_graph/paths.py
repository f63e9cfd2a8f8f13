"""Why a node path or name finds nothing, for the graph's errors: the ambiguous name's paths,
where a path stopped matching and the children there, or the closest names (difflib)."""

from __future__ import annotations

import difflib

ROOT = "WORLD"  # the root node's name and path
SHOWN = 8  # paths or children an error lists before "and N more"


def _listed(items: list[str]) -> str:
    more = f" and {len(items) - SHOWN} more" if len(items) > SHOWN else ""
    return ", ".join(repr(c) for c in items[:SHOWN]) + more


def not_found(g, key: str) -> str:
    """The message for `key`, which is no path of graph `g` and no unique bare name in it."""
    if "/" not in key:
        hits = g._by_name.get(key, [])
        if len(hits) > 1:
            return (f"node name {key!r} is ambiguous: {len(hits)} nodes have it "
                    f"({_listed([g._paths[h] for h in hits])}); give the full path")
        close = difflib.get_close_matches(key, list(g._by_name), n=3)
    else:
        # the deepest existing prefix says where the path stopped matching
        close = []
        parts = key.split("/")
        for k in range(len(parts) - 1, 0, -1):
            pre = "/".join(parts[:k])
            if pre in g._path_index:
                kids = [g._names[c] for c in g._children[g._path_index[pre]]]
                close = [pre + "/" + c for c in difflib.get_close_matches(parts[k], kids, n=3)]
                if not close:
                    return (f"no node at path {key!r}: {pre!r} has no child {parts[k]!r} "
                            f"(its children: {_listed(kids) or 'none'})")
                break
        if not close and g._n <= 5000:  # a forest's 30,000 paths would take long to compare
            close = difflib.get_close_matches(key, g._paths, n=3)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    return f"no node at path or with name {key!r}{hint} (paths start with {ROOT!r})"
