"""MuJoCo's own ``mj_step1`` and ``mj_step2`` called from a kernel.

A compiled loop steps the physics without coming back to Python: it calls the C
functions of the MuJoCo library the Python bindings loaded (the same library, so the
same code and the same global state), by their addresses, on the ``mjModel`` and
``mjData`` the bindings' objects wrap (their ``_address``). :func:`call` is the one
numba intrinsic this takes (``_call``): a call through a function pointer ``void f(mjModel*,
mjData*)``, the addresses passed as integers, so the compiled code holds none of them
and stays cacheable.
"""

import ctypes
import functools
from collections.abc import Callable
from pathlib import Path
from typing import cast

import mujoco
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

# where the addresses sit in a calls array: mj_step1, mj_step2, the model, the data
STEP1, STEP2, MODEL, DATA = range(4)


@intrinsic
def _call(typingctx, function, model, data):  # type: ignore[no-untyped-def]
    """``function(model, data)``: three int64 addresses, ``void f(mjModel*, mjData*)``."""
    del typingctx, function, model, data  # numba passes the argument types; all are int64
    signature = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, arguments):  # type: ignore[no-untyped-def]
        pointer = cgutils.voidptr_t
        function_type = ir.FunctionType(ir.VoidType(), [pointer, pointer])
        target = builder.inttoptr(arguments[0], function_type.as_pointer())
        builder.call(
            target,
            [builder.inttoptr(arguments[1], pointer), builder.inttoptr(arguments[2], pointer)],
        )
        return context.get_dummy_value()

    return signature, codegen


# as the kernels call it (numba passes the typing context itself)
call = cast(Callable[[int, int, int], None], _call)


def library() -> ctypes.CDLL | None:
    """The MuJoCo library that the bindings load (beside them in the package), or None."""
    folder = Path(mujoco.__file__).parent
    names = sorted(folder.glob("libmujoco.so*")) + sorted(folder.glob("libmujoco*.dylib"))
    names += sorted(folder.glob("mujoco.dll"))
    for path in names:
        try:
            return ctypes.CDLL(str(path))
        except OSError:
            continue
    return None


@functools.cache
def step_addresses() -> tuple[int, int] | None:
    """The addresses of ``mj_step1`` and ``mj_step2`` (looked up once), or None: no library."""
    found = library()
    if found is None:
        return None
    first = ctypes.cast(found.mj_step1, ctypes.c_void_p).value
    second = ctypes.cast(found.mj_step2, ctypes.c_void_p).value
    if not first or not second:
        return None
    return first, second
