"""What the two fast tiers (`blocks`, `vectorized`) share: the `NotHandled` hand-over signal,
numpy's number parser called so that it cannot misread a token, and OBJ index resolution
over whole arrays (Appendix B1 of the Advanced Visualizer manual: indices are 1-based, or
negative counting back from the last element defined before the line).
"""

from __future__ import annotations

import warnings

import numpy as np

from .text import byte_class

IS_DIGIT = byte_class(b"0123456789")


class NotHandled(Exception):
    """Raised by a fast tier, deliberately, where it meets input it does not take: a layout
    it does not read, or a broken file (the reference reader then names the line). parse_obj
    catches this and nothing else, so a bug in a fast tier surfaces as itself."""


def parse_numbers(text, dtype, expected: int | None = None) -> np.ndarray:
    """The whitespace-separated numbers of `text` (bytes or a uint8 array) by np.fromstring,
    in C and correctly rounded. NotHandled where numpy could not read the text to its end
    (it says so with a ValueError or a DeprecationWarning) or read another count than
    `expected`; callers check the bytes first, so that each token reads as one number."""
    raw = text if isinstance(text, bytes) else text.tobytes()
    if not raw or raw.isspace():
        out = np.zeros(0, dtype=dtype)  # fromstring reads blank text as one bogus number
    else:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                out = np.fromstring(raw, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            raise NotHandled from None
    if expected is not None and out.size != expected:
        raise NotHandled
    return out


def resolve(idx: np.ndarray, defined_before) -> np.ndarray:
    """OBJ indices (1-based or negative; 0 marks an absent field) to 0-based (-1: absent).
    `defined_before`: the number of elements defined before the corners' lines, one int for
    all or one per corner. NotHandled if any index is out of range."""
    if idx.size == 0:
        return idx
    if np.isscalar(defined_before):
        lo, hi = idx.min(), idx.max()
        if hi > defined_before or lo < -defined_before:
            raise NotHandled
        if lo > 0:
            return idx - 1  # the usual case: all positive, nothing absent
        out = np.where(idx > 0, idx - 1, defined_before + idx)
    else:
        out = np.where(idx > 0, idx - 1, defined_before + idx)
        if ((idx > defined_before) | (out < 0)).any():
            raise NotHandled
    out[idx == 0] = -1
    return out
