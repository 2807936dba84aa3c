"""The preview reconstruction sparsegrid.reconstruct (pull-push on a vertex-aligned pyramid, one
pyramid per class of pixels) against a straightforward numpy reference written from its
specification, and the properties the specification promises.

`reference_reconstruct` builds the pyramid node by node in float64: pull (a coarse node keeps the
value of the known fine node it sits on, else averages the known fine nodes around it with the taps
1-2-1 x 1-2-1), then push the bilinear value of the coarser level into the unknown ones. The
binding computes in float32, so its `filled` is compared with a relative tolerance of 1e-5 and
`valid` exactly, on random images of 1, 3 and 4 channels, masks from empty to full, sizes from 1 x 1
to 64 x 48 (odd, even, not powers of two), without classes, with random classes 0..2 and with a
class that has no known pixel (its pixels must be invalid, exactly them).

Four small cases worked by hand from the specification and the properties are checked on the
binding and on the reference alike (which is how the reference is checked): known pixels come back
bitwise; known pixels on the lattice of multiples of s = 2, 4, 8 reproduce a linear function in
every lattice cell whose corners are inside the image (all of an s k + 1 image); constant images
stay constant (exactly for constants whose sums are exact); the result does not depend on what the
image holds at unknown pixels (garbage, NaN and inf there); a pixel never takes the values of
another class. Bad arguments raise ValueError with a message."""

# ctest labels: rendering
import numpy as np
import pytest

import sparsegrid

SIZES = [(1, 1), (1, 23), (19, 1), (5, 7), (16, 16), (33, 20), (64, 48)]  # (height, width)
DENSITIES = (0.0, 0.01, 0.1, 0.5, 0.9, 1.0)
RTOL = 1e-5


def pull(weight, value):
    """The next coarser level: node (i, j) sits on (2i, 2j); it keeps the value of that fine node
    if it is known, else averages the known fine nodes around it with the taps
    h = (2 if dy == 0 else 1) * (2 if dx == 0 else 1)."""
    fine_height, fine_width = weight.shape
    height, width = (fine_height + 1) // 2, (fine_width + 1) // 2
    coarse_weight = np.zeros((height, width), int)
    coarse_value = np.zeros((height, width, value.shape[2]))
    for i in range(height):
        for j in range(width):
            if weight[2 * i, 2 * j] == 1:
                coarse_weight[i, j] = 1
                coarse_value[i, j] = value[2 * i, 2 * j]
                continue
            total, accumulated = 0, np.zeros(value.shape[2])
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    y, x = 2 * i + dy, 2 * j + dx
                    if 0 <= y < fine_height and 0 <= x < fine_width and weight[y, x] == 1:
                        h = (2 if dy == 0 else 1) * (2 if dx == 0 else 1)
                        total += h
                        accumulated += h * value[y, x]
            if total > 0:
                coarse_weight[i, j] = 1
                coarse_value[i, j] = accumulated / total
    return coarse_weight, coarse_value


def push(weight, value, coarse_value):
    """Fills the unknown nodes of a level (in place) with the plain average of the coarse nodes
    around them: rows {y / 2} for even y, {(y - 1) / 2, (y + 1) / 2} for odd y (columns likewise),
    those inside the coarse level."""
    coarse_height, coarse_width = coarse_value.shape[:2]
    for y in range(weight.shape[0]):
        for x in range(weight.shape[1]):
            if weight[y, x] == 0:
                rows = [y // 2] if y % 2 == 0 else [(y - 1) // 2, (y + 1) // 2]
                columns = [x // 2] if x % 2 == 0 else [(x - 1) // 2, (x + 1) // 2]
                kept = [coarse_value[r, c] for r in rows for c in columns if r < coarse_height and c < coarse_width]
                value[y, x] = sum(kept) / len(kept)


def reference_class(image, known):
    """Level 0 pushed for one class ((H, W, C) float64), or None when the class has no known pixel."""
    weights = [known.astype(int)]
    values = [np.where(known[:, :, None], image, 0.0)]  # never touches the unknown pixels' values
    while weights[-1].shape != (1, 1):
        coarse_weight, coarse_value = pull(weights[-1], values[-1])
        weights.append(coarse_weight)
        values.append(coarse_value)
    if weights[-1][0, 0] == 0:
        return None
    for level in range(len(weights) - 2, -1, -1):
        push(weights[level], values[level], values[level + 1])
    return values[0]


def reference_reconstruct(image, rendered, classes=None):
    """The specification in plain loops: (filled, valid), `filled` in float64 with the shape of
    `image` (its values stay where valid is False: the specification leaves them open)."""
    image = np.asarray(image)
    flat = image.ndim == 2
    planes = image[:, :, None] if flat else image
    rendered = np.asarray(rendered, bool)
    classes = np.zeros(rendered.shape, int) if classes is None else np.asarray(classes)
    filled = planes.astype(np.float64)
    valid = np.ones(rendered.shape, bool)
    for c in np.unique(classes):
        members = classes == c
        known = rendered & members
        pushed = reference_class(planes.astype(np.float64), known)
        if pushed is None:
            valid[members] = False
        else:
            filled[members & ~known] = pushed[members & ~known]
    return (filled[:, :, 0] if flat else filled), valid


def binding(image, rendered, classes=None):
    return sparsegrid.reconstruct(image, rendered, classes=classes)


IMPLEMENTATIONS = [pytest.param(binding, id="binding"), pytest.param(reference_reconstruct, id="reference")]


def random_classes(rng, shape, mode):
    """None, random classes 0..2, or random classes 0..2 with at least one pixel of class 2."""
    if mode == "none":
        return None
    classes = rng.integers(0, 3, shape).astype(np.uint8)
    if mode == "missing":
        classes.flat[rng.integers(classes.size)] = 2
    return classes


def assert_filled_close(filled, expected, valid, scale):
    """`filled` within RTOL of `expected` where valid (relative to the values' scale near zero)."""
    got, want = np.asarray(filled, np.float64)[valid], expected[valid]
    assert np.all(np.isfinite(got)), "a valid pixel is not finite"
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * scale)


WORKED_EXAMPLES = [
    # Worked by hand from the specification (NaN: unknown). 3 x 3: level 1 holds 0 at (0, 0) and 9
    # at (1, 1), its other nodes see no known pixel; the top keeps the 0 it sits on, which fills
    # (0, 1) and (1, 0) of level 1.
    ([[0, "nan", "nan"], ["nan", "nan", "nan"], ["nan", "nan", 9]], [[0, 0, 0], [0, 2.25, 4.5], [0, 4.5, 9]]),
    # 1 x 5: level 1 is (0, 9, 8) (node 2 sees only pixel 3), so pixel 1 is (0 + 9) / 2.
    ([[0, "nan", 9, 8, "nan"]], [[0, 4.5, 9, 8, 8]]),
    # 1 x 4: level 1 is (3, 5); pixel 3 has only coarse column 1 (column 2 is outside).
    ([["nan", 3, 5, "nan"]], [[3, 3, 5, 5]]),
    # 1 x 7: no level-1 node sits on a known pixel; each averages the known pixels beside it
    # (equal taps in one row): level 1 is (2, 3, 5, 6).
    ([["nan", 2, "nan", 4, "nan", 6, "nan"]], [[2, 2, 3, 4, 5, 6, 6]]),
]


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("example,expected", WORKED_EXAMPLES)
def test_worked_examples(reconstruct, example, expected):
    image = np.array(example, np.float32)
    filled, valid = reconstruct(image, ~np.isnan(image))
    assert valid.all()
    np.testing.assert_allclose(np.asarray(filled, np.float64), np.array(expected), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("mode", ["none", "random", "missing"])
@pytest.mark.parametrize("height,width", SIZES)
def test_binding_equals_reference(height, width, mode, rng):
    for density in DENSITIES:
        scale = float(rng.choice([1.0, 1e3]))
        image4 = rng.uniform(-scale, scale, (height, width, 4)).astype(np.float32)
        rendered = rng.random((height, width)) < density
        classes = random_classes(rng, (height, width), mode)
        if mode == "missing":
            rendered &= classes != 2
        expected4, expected_valid = reference_reconstruct(image4, rendered, classes)
        for channels in (1, 3, 4):
            image = np.ascontiguousarray(image4[:, :, :channels])
            filled, valid = sparsegrid.reconstruct(image, rendered, classes=classes)
            context = f"density {density}, {channels} channels"
            assert filled.shape == image.shape, context
            assert valid.shape == (height, width) and valid.dtype == bool, context
            assert np.array_equal(valid, expected_valid), context
            assert_filled_close(filled, expected4[:, :, :channels], valid, scale)
        if mode == "missing":
            assert not valid[classes == 2].any()
        if density == 0.0:
            assert not valid.any()
        if density == 1.0 and mode != "missing":
            assert valid.all() and np.array_equal(filled, image4)


@pytest.mark.parametrize("height,width", [(1, 1), (5, 7), (33, 20)])
def test_two_dimensional_and_strided_images(height, width, rng):
    """A 2-D image gives a 2-D `filled`, the same as its one channel; a strided view (every other
    channel of a wider array) the same as its contiguous copy."""
    image = rng.uniform(-1, 1, (height, width, 6)).astype(np.float32)
    rendered = rng.random((height, width)) < 0.3
    rendered[0, 0] = True
    classes = random_classes(rng, (height, width), "random")
    one = np.ascontiguousarray(image[:, :, 2])
    flat, flat_valid = sparsegrid.reconstruct(one, rendered, classes=classes)
    three, three_valid = sparsegrid.reconstruct(one[:, :, None], rendered, classes=classes)
    assert flat.shape == (height, width)
    assert np.array_equal(flat_valid, three_valid)
    assert np.array_equal(flat[flat_valid], three[:, :, 0][three_valid])
    expected, expected_valid = reference_reconstruct(one, rendered, classes)
    assert np.array_equal(flat_valid, expected_valid)
    assert_filled_close(flat, expected, flat_valid, 1.0)
    view = image[:, :, ::2]
    strided, strided_valid = sparsegrid.reconstruct(view, rendered, classes=classes)
    contiguous, contiguous_valid = sparsegrid.reconstruct(np.ascontiguousarray(view), rendered, classes=classes)
    assert np.array_equal(strided_valid, contiguous_valid)
    assert np.array_equal(strided[strided_valid], contiguous[contiguous_valid])


@pytest.mark.parametrize("height,width", [(16, 16), (33, 20)])
def test_classes_are_reconstructed_on_their_own(height, width, rng):
    """Classes all 0 are no classes; each class's pixels are what that class's known pixels alone
    give (bitwise: the same computation)."""
    image = rng.uniform(-1, 1, (height, width, 3)).astype(np.float32)
    rendered = rng.random((height, width)) < 0.2
    rendered[0, 0] = True
    plain = sparsegrid.reconstruct(image, rendered)
    zeros = sparsegrid.reconstruct(image, rendered, classes=np.zeros((height, width), np.uint8))
    assert np.array_equal(plain[1], zeros[1]) and plain[1].all()
    assert np.array_equal(plain[0], zeros[0])
    classes = random_classes(rng, (height, width), "random")
    filled, valid = sparsegrid.reconstruct(image, rendered, classes=classes)
    for c in range(3):
        members = classes == c
        alone, alone_valid = sparsegrid.reconstruct(image, rendered & members)
        assert np.array_equal(valid[members], alone_valid[members])
        assert np.array_equal(filled[members & valid], alone[members & valid])


def special_image(rng, shape):
    """Random float32 values of full mantissa, with -0.0, tiny and huge normal values among them."""
    image = (rng.uniform(-1, 1, shape) * 10.0 ** rng.integers(-30, 30, shape)).astype(np.float32)
    image.flat[rng.integers(image.size, size=max(1, image.size // 10))] = -0.0
    image.flat[0] = np.float32(1.0) / np.float32(3.0)
    return image


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("height,width", [(1, 1), (1, 23), (5, 7), (33, 20)])
def test_known_pixels_are_returned_bitwise(reconstruct, height, width, rng):
    for channels in (1, 4):
        image = special_image(rng, (height, width, channels))
        for mode in ("none", "random"):
            for density in (0.05, 0.5, 1.0):
                rendered = rng.random((height, width)) < density
                classes = random_classes(rng, (height, width), mode)
                filled, valid = reconstruct(image, rendered, classes)
                assert valid[rendered].all()
                got = np.asarray(filled)[rendered].astype(np.float32)
                assert np.array_equal(got.view(np.uint32), image[rendered].view(np.uint32))


def lattice_shapes():
    shapes = []
    for s in (2, 4, 8):
        whole = [(4 * s + 1, 3 * s + 1), (2 * s + 1, 5 * s + 1), (1, 5 * s + 1), (3 * s + 1, 1), (s + 1, s + 1)]
        other = [(4 * s + 3, 3 * s - 1), (2 * s, 5 * s), (3 * s + s // 2, 7 * s + 1), (s + 1, 2 * s + 1 + s // 2)]
        shapes += [(s, h, w) for h, w in whole + other]
    return shapes


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("s,height,width", lattice_shapes())
def test_lattice_reproduces_linear_functions(reconstruct, s, height, width, rng):
    """Known pixels at the multiples of s: a + b x + c y comes back in every lattice cell whose four
    corners are inside the image (the whole image when its sides are s k + 1)."""
    a, b, c = rng.uniform(-2, 2, 3)
    y, x = np.mgrid[0:height, 0:width]
    linear = np.stack([a + b * x + c * y, 1.0 - 0.5 * x + 0.25 * y], axis=2).astype(np.float32)
    image = np.where(rng.random((height, width, 1)) < 0.5, rng.uniform(-1e6, 1e6, linear.shape), linear)
    image = image.astype(np.float32)
    rendered = (y % s == 0) & (x % s == 0)
    image[rendered] = linear[rendered]
    filled, valid = reconstruct(image, rendered)
    assert valid.all()
    inside = (y <= s * ((height - 1) // s)) & (x <= s * ((width - 1) // s))
    if (height - 1) % s == 0 and (width - 1) % s == 0:
        assert inside.all()
    scale = float(np.abs(linear).max())
    got = np.asarray(filled, np.float64)[inside]
    np.testing.assert_allclose(got, linear.astype(np.float64)[inside], rtol=RTOL, atol=RTOL * scale)


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("height,width", [(1, 9), (5, 7), (16, 16), (33, 20), (64, 48)])
def test_constant_images_stay_constant(reconstruct, height, width, rng):
    """Exactly for constants whose sums and averages are exact in float32, within RTOL for others."""
    for mode in ("none", "random"):
        rendered = rng.random((height, width)) < 0.15
        rendered[0, 0] = True
        classes = random_classes(rng, (height, width), mode)
        for constant in (1.0, 0.0, -0.5, 0.25, 2.0):
            image = np.full((height, width, 3), constant, np.float32)
            filled, valid = reconstruct(image, rendered, classes)
            assert np.array_equal(valid, reference_reconstruct(image, rendered, classes)[1])
            assert np.all(np.asarray(filled)[valid] == constant), constant
        for constant in (0.1, -3.7, 1234.567):
            image = np.full((height, width, 1), constant, np.float32)
            filled, valid = reconstruct(image, rendered, classes)
            got = np.asarray(filled, np.float64)[valid]
            np.testing.assert_allclose(got, np.float64(np.float32(constant)), rtol=RTOL, atol=0)


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("height,width", [(1, 1), (1, 23), (19, 1), (5, 7), (33, 20), (64, 48)])
def test_unknown_pixels_do_not_matter(reconstruct, height, width, rng):
    """Garbage (NaN, inf, huge values) at the unknown pixels leaves the result bitwise the same."""
    for mode in ("none", "random", "missing"):
        for density in (0.0, 0.05, 0.5):
            image = rng.uniform(-1, 1, (height, width, 3)).astype(np.float32)
            rendered = rng.random((height, width)) < density
            classes = random_classes(rng, (height, width), mode)
            if mode == "missing":
                rendered &= classes != 2
            filled, valid = reconstruct(image, rendered, classes)
            garbage = image.copy()
            unknown = ~rendered
            noise = rng.choice(np.array([np.nan, np.inf, -np.inf, 3e38, -1e30, 0.0], np.float32), garbage.shape)
            garbage[unknown] = noise[unknown]
            other, other_valid = reconstruct(garbage, rendered, classes)
            assert np.array_equal(valid, other_valid)
            assert np.all(np.isfinite(np.asarray(other)[other_valid]))
            assert np.array_equal(np.asarray(filled)[valid], np.asarray(other)[other_valid])


@pytest.mark.parametrize("reconstruct", IMPLEMENTATIONS)
@pytest.mark.parametrize("height,width", [(1, 23), (5, 7), (16, 16), (33, 20), (64, 48)])
def test_pixels_never_take_values_of_another_class(reconstruct, height, width, rng):
    """Class 0 known all 1 and class 1 known all 0: exactly 1 and 0 on their pixels. With values
    in disjoint ranges per class, every class's pixels stay within its own range."""
    for density in (0.02, 0.2, 0.7):
        classes = rng.integers(0, 2, (height, width)).astype(np.uint8)
        classes[0, 0], classes[0, -1] = 0, 1
        rendered = rng.random((height, width)) < density
        rendered[0, 0] = rendered[0, -1] = True
        image = np.where(classes[:, :, None] == 0, 1.0, 0.0).astype(np.float32)
        image = np.where(rendered[:, :, None], image, np.float32(0.5)).repeat(2, axis=2)
        filled, valid = reconstruct(image, rendered, classes)
        assert valid.all()
        assert np.all(np.asarray(filled)[classes == 0] == 1.0)
        assert np.all(np.asarray(filled)[classes == 1] == 0.0)
        classes = random_classes(rng, (height, width), "random")
        rendered = rng.random((height, width)) < density
        ranges = np.array([[10.0, 11.0], [-11.0, -10.0], [0.0, 1.0]])
        low, high = ranges[classes][:, :, 0:1], ranges[classes][:, :, 1:2]
        image = (low + (high - low) * rng.random((height, width, 3))).astype(np.float32)
        image[~rendered] = 100.0
        filled, valid = reconstruct(image, rendered, classes)
        filled = np.asarray(filled, np.float64)
        for c, (lo, hi) in enumerate(ranges):
            here = (classes == c) & valid
            assert np.all(filled[here] >= lo - 11.0 * RTOL) and np.all(filled[here] <= hi + 11.0 * RTOL), c


@pytest.mark.parametrize(
    "image,rendered,classes",
    [
        (np.zeros(5, np.float32), np.zeros(5, bool), None),
        (np.zeros((), np.float32), np.zeros((), bool), None),
        (np.zeros((2, 3, 4, 1), np.float32), np.zeros((2, 3), bool), None),
        (np.zeros((2, 3, 4), np.float32), np.zeros((3, 2), bool), None),
        (np.zeros((2, 3), np.float32), np.zeros((2, 4), bool), None),
        (np.zeros((2, 3, 4), np.float32), np.zeros((2, 3, 4), bool), None),
        (np.zeros((2, 3, 4), np.float32), np.zeros(6, bool), None),
        (np.zeros((2, 3, 4), np.float32), np.zeros((2, 3), bool), np.zeros((3, 2), np.uint8)),
        (np.zeros((2, 3), np.float32), np.zeros((2, 3), bool), np.zeros((2, 3, 1), np.uint8)),
        (np.zeros((2, 3, 1), np.float32), np.zeros((2, 3), bool), np.zeros(6, np.uint8)),
    ],
)
def test_bad_arguments_raise(image, rendered, classes):
    with pytest.raises(ValueError, match=r"\S"):
        sparsegrid.reconstruct(image, rendered, classes=classes)
