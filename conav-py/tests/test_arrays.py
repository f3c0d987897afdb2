"""Every accepted form of points (scalars, complex and real arrays of any shape and dtype,
lists, non-contiguous views) gives the same answers as the flat complex128 evaluation; bad
dtypes and shapes raise TypeError/ValueError; NaN and outside points raise conav.EvalError
naming the index, or give NaN rows with errors="nan"."""

import numpy as np
import pytest

import conav
from conftest import interior_points


@pytest.fixture(scope="module")
def pts(fig2_scene, fig2):
    return interior_points(fig2_scene, fig2, 24, seed=5)


def reference(T, z):
    return T.eval(np.ascontiguousarray(z, dtype=np.complex128).ravel())


@pytest.mark.parametrize("shape", [(24,), (4, 6), (2, 3, 4), (1, 24, 1)])
def test_complex_shapes(fig2, pts, shape):
    z = pts.reshape(shape)
    w, dw = fig2(z)
    w0, dw0 = reference(fig2, pts)
    assert w.shape == shape and dw.shape == shape and w.dtype == np.complex128
    assert np.array_equal(w.ravel(), w0) and np.array_equal(dw.ravel(), dw0)


@pytest.mark.parametrize("shape", [(24,), (4, 6), (2, 3, 4)])
def test_real_pairs(fig2, pts, shape):
    xy = np.stack([pts.real, pts.imag], -1).reshape(shape + (2,))
    w, dw = fig2.eval(xy)
    w0, dw0 = reference(fig2, pts)
    assert w.shape == shape + (2,) and w.dtype == np.float64
    assert np.array_equal(w[..., 0].ravel(), w0.real) and np.array_equal(w[..., 1].ravel(), w0.imag)
    assert np.array_equal(dw[..., 0].ravel(), dw0.real) and np.array_equal(dw[..., 1].ravel(), dw0.imag)


def test_scalars_and_lists(fig2, pts):
    w0, dw0 = reference(fig2, pts)
    w, dw = fig2(complex(pts[0]))
    assert isinstance(w, complex) and w == w0[0] and dw == dw0[0]
    assert fig2(0.0) == fig2(0j) == fig2(0)
    w, _ = fig2([complex(p) for p in pts[:3]])
    assert np.array_equal(w, w0[:3])
    w, _ = fig2([[p.real, p.imag] for p in pts[:3]])
    assert w.shape == (3, 2) and np.array_equal(w[:, 0], w0[:3].real)
    w, dw = fig2(np.zeros(0, complex))
    assert w.shape == (0,) and dw.shape == (0,)
    w, _ = fig2(np.zeros((0, 2)))
    assert w.shape == (0, 2)
    w, _ = fig2(np.array(pts[1]))
    assert w.shape == () and w == w0[1]


@pytest.mark.parametrize("dtype", [np.complex64, np.float32, np.int32, np.int64, np.uint8])
def test_dtypes_are_converted(fig2, dtype):
    if np.dtype(dtype).kind == "c":
        z = np.array([0.1 + 0.2j, -0.3 + 0.05j], dtype=dtype)
        w, _ = fig2(z)
        w0, _ = fig2(z.astype(np.complex128))
    else:
        z = np.array([[0, 0], [1, 0]], dtype=dtype)
        w, _ = fig2(z)
        w0, _ = fig2(z.astype(np.float64))
    assert np.array_equal(w, w0)


def test_non_contiguous(fig2, pts):
    w0, dw0 = reference(fig2, pts)
    strided = np.repeat(pts, 2)[::2]
    assert not strided.flags.c_contiguous
    assert np.array_equal(fig2(strided)[0], w0)
    grid = pts.reshape(4, 6)
    assert np.array_equal(fig2(grid.T)[0], w0.reshape(4, 6).T)
    fortran = np.asfortranarray(grid)
    assert np.array_equal(fig2(fortran)[1], dw0.reshape(4, 6))
    xy = np.stack([pts.real, pts.imag], 0).T  # (24, 2), column-major
    assert not xy.flags.c_contiguous
    assert np.array_equal(fig2(xy)[0][:, 1], w0.imag)


def test_bad_dtypes_and_shapes(fig2):
    with pytest.raises(TypeError, match="dtype"):
        fig2(np.array(["a", "b"]))
    with pytest.raises(TypeError, match="dtype"):
        fig2(np.array([True, False]))
    with pytest.raises(TypeError):
        fig2(np.array([object(), object()]))
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        fig2(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        fig2(np.zeros(5))
    with pytest.raises(ValueError, match="errors"):
        fig2(0j, errors="ignore")
    with pytest.raises(TypeError):
        fig2("0.1+0.2j")


def test_nan_and_outside(fig2, pts):
    z = pts[:6].reshape(2, 3).copy()
    z[1, 1] = complex(np.nan, 0.0)
    with pytest.raises(conav.EvalError, match=r"z\[1, 1\]: point \(NaN, 0\) is not a finite number"):
        fig2(z)
    w, dw = fig2(z, errors="nan")
    w0, dw0 = fig2(pts[:6].reshape(2, 3))
    mask = np.ones((2, 3), bool)
    mask[1, 1] = False
    assert np.isnan(w[1, 1].real) and np.isnan(w[1, 1].imag) and np.isnan(dw[1, 1].real)
    assert np.array_equal(w[mask], w0[mask]) and np.array_equal(dw[mask], dw0[mask])
    with pytest.raises(conav.EvalError, match=r"z\[0\]: point \(5, 0\) is outside the workspace: beyond the outer boundary"):
        fig2(np.array([5.0, 0.0, 0.0])[:, None] * np.array([1.0, 0.0]))
    with pytest.raises(conav.EvalError, match=r"inside obstacles\[0\]"):
        fig2(0.55 + 0.33j)
    with pytest.raises(conav.EvalError):
        fig2(complex(np.inf, 0))
    zi, _ = fig2.inverse(np.array([0.0, 2.0 + 0j]), errors="nan")
    assert abs(zi[0] - fig2.center) < 1e-14 and np.isnan(zi[1].real)
    with pytest.raises(conav.InverseError, match=r"w\[1\]: point \(2, 0\) is outside the sphere world"):
        fig2.inverse(np.array([0.0, 2.0 + 0j]))


def test_locate(fig2):
    z = np.array([0j, 5.0, 0.55 + 0.33j, 1.6, np.nan])
    loc, bnd = fig2.locate(z)
    assert list(loc) == [conav.INSIDE, conav.OUTSIDE, conav.OUTSIDE, conav.ON_BOUNDARY, conav.OUTSIDE]
    assert list(bnd) == [-1, 0, 1, 0, 0]
    assert fig2.locate(0j) == (conav.INSIDE, -1)
    loc, _ = fig2.locate(np.zeros((3, 4, 2)))
    assert loc.shape == (3, 4)


def unaligned(a):
    """A copy of `a` whose data starts one byte off the element alignment."""
    buf = np.zeros(a.nbytes + 1, np.uint8)
    out = np.frombuffer(buf.data, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    out[...] = a
    assert not out.flags.aligned and out.flags.c_contiguous
    return out


def test_unaligned_arrays(fig2, pts):
    w0, dw0 = reference(fig2, pts)
    w, dw = fig2(unaligned(pts))
    assert np.array_equal(w, w0) and np.array_equal(dw, dw0)
    xy = np.stack([pts.real, pts.imag], -1)
    w, _ = fig2(unaligned(xy))
    assert np.array_equal(w[:, 0], w0.real) and np.array_equal(w[:, 1], w0.imag)
    uni = conav.Unicycle(fig2.navigation())
    poses = np.stack([pts.real, pts.imag, np.zeros(24)], -1)
    v, omega = uni.command(poses)
    assert [np.array_equal(a, b) for a, b in zip(uni.command(unaligned(poses)), (v, omega))] == [True, True]
