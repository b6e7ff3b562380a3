"""The compile notice: one line when numba really compiles inside the block, a closing count, silence when warm."""

import numba

from ttr_core.jit import compile_notice


def test_notice_and_count_on_a_real_compile_and_silence_when_warm(capsys):
    """A cold kernel prints the notice and 'compiled 1 kernel'; the same call again prints nothing."""

    @numba.njit
    def triple(x):
        return 3 * x

    with compile_notice("the tripling kernel"):
        assert triple(2) == 6
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("ttr: compiling the tripling kernel with numba")
    assert err[1].startswith("ttr: compiled 1 kernel in ")
    with compile_notice("the tripling kernel"):
        assert triple(3) == 9
    assert capsys.readouterr().err == ""


def test_two_kernels_are_counted(capsys):
    """Two cold kernels called in one block are counted as two, whatever helpers they compile."""

    @numba.njit
    def helper(x):
        return x + 1

    @numba.njit
    def outer(x):
        return helper(x) * 2

    @numba.njit
    def other(x):
        return x - 1

    with compile_notice("two kernels"):
        outer(1)
        other(1)
    assert "compiled 2 kernels in" in capsys.readouterr().err
