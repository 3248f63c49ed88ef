"""A numba compiler pipeline that marks a function's array arguments ``noalias``.

LLVM only vectorizes the kernel's lane loops when it can prove that the workspace it
writes does not overlap the terrain table it gathers from; without ``restrict`` it
gives up ("cannot identify array bounds"). Numba sets the LLVM ``noalias`` attribute
from ``Flags.noalias`` (it does so itself for parfor bodies) but has no decorator
option for it, so this pipeline sets the flag before lowering.

Only for functions whose array arguments never share memory.
"""

from __future__ import annotations

from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import LoweringPass, register_pass
from numba.core.typed_passes import NativeLowering


@register_pass(mutates_CFG=False, analysis_only=True)
class _MarkNoAlias(LoweringPass):
    _name = "taga_mark_noalias"

    def __init__(self) -> None:
        LoweringPass.__init__(self)

    def run_pass(self, state) -> bool:  # noqa: ANN001 - numba's pass protocol
        state.flags.noalias = True
        return False


class NoAliasCompiler(CompilerBase):
    """The default nopython pipeline with ``noalias`` set before native lowering."""

    def define_pipelines(self):  # noqa: ANN201 - numba's pipeline protocol
        pm = DefaultPassBuilder.define_nopython_pipeline(self.state)
        for index, (pass_cls, _) in enumerate(pm.passes):
            if pass_cls is NativeLowering:
                pm.passes.insert(index, (_MarkNoAlias, "mark array arguments noalias"))
                break
        else:  # pragma: no cover - a numba without NativeLowering
            raise RuntimeError("numba pipeline has no NativeLowering pass")
        pm.finalize()
        return [pm]
