"""Cache prefetch hints for the compiled collapse loops (numba intrinsics around LLVM's
llvm.prefetch): the loops are mostly waiting for memory, and asking for rows they will read a
little later lets those misses overlap with work (measured in _engine.py, qem.py, melax.py,
_heap.py). A prefetch never faults, so a hint past an array's end is harmless.

numba's on-disk cache keys a function on its own file only: after editing this module, delete
geometry/simplification/__pycache__/*.nbi and *.nbc (the loops inline these)."""

from __future__ import annotations

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def prefetch_row(typingctx, arr, i):
    """Hint the CPU to fetch row i of a C-contiguous 2-D float64 array (both of the cache lines
    an 80-byte quadric row can span) while other work goes on: the loops' costliest waits are
    for rows of vertices they will read a little later."""
    def codegen(context, builder, sig, args):
        aryty = sig.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        idx = context.cast(builder, args[1], sig.args[1], types.intp)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [idx, context.get_constant(types.intp, 0)])
        i8p, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]),
                                            "llvm.prefetch.p0")
        p8 = builder.bitcast(ptr, i8p)
        for line in (p8, builder.gep(p8, [ir.Constant(ir.IntType(64), 64)])):
            builder.call(fn, [line, i32(0), i32(3), i32(1)])  # read, keep in all cache levels, data
        return context.get_dummy_value()
    return types.void(arr, i), codegen


@intrinsic
def prefetch_at(typingctx, arr, i):
    """Hint the CPU to fetch the cache line of element i of a 1-D array (as prefetch_row)."""
    def codegen(context, builder, sig, args):
        aryty = sig.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        idx = context.cast(builder, args[1], sig.args[1], types.intp)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [idx])
        i8p, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]),
                                            "llvm.prefetch.p0")
        builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(3), i32(1)])
        return context.get_dummy_value()
    return types.void(arr, i), codegen


@njit(cache=True, inline="always")
def prefetch_faces(v, T, vstart, vcount, refs):
    """Request the rows of T of v's faces (v < 0: nothing): a loop that will read the faces of
    several vertices asks for all of them first, so the misses overlap instead of queueing
    one list, then its faces, behind another."""
    if v >= 0:
        for j in range(vstart[v], vstart[v] + vcount[v]):
            prefetch_at(T[:, 0], refs[j])
