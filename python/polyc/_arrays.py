"""Turning what users pass (lists, scalars, arrays of any shape) into the 1-D contiguous arrays
of one dtype that the extension reads, without a copy when they already are, with errors that
name the argument."""

import numpy as np


def as_inputs(named, dtype):
    """named: [(name, value)]. Returns (1-D arrays of `dtype`, the common shape)."""
    arrays = []
    for name, value in named:
        a = np.asarray(value)
        if a.dtype.kind not in "fiub":
            raise TypeError(
                f"{name}: expected real numbers (a float32 or float64 array), got dtype {a.dtype}"
            )
        arrays.append(a)
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for (n, _), a in zip(named, arrays))
        raise ValueError(
            f"input shapes do not match: {shapes} (give arrays of one shape, or scalars)"
        ) from None
    flat = []
    for a in arrays:
        if a.shape != shape:
            a = np.broadcast_to(a, shape)
        # ravel and ascontiguousarray return `a` itself when it is contiguous and of `dtype`.
        flat.append(np.ascontiguousarray(a, dtype=dtype).ravel())
    return flat, shape


def reshape_outputs(out, shape):
    """Each array of the dict back to the inputs' shape (a view, no copy)."""
    if len(shape) == 1:
        return out
    return {k: v.reshape(shape) for k, v in out.items()}
