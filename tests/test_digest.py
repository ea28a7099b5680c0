"""Content digests: a description that changes whenever the content does."""

from dataclasses import dataclass

import numpy as np
import pytest

from tracktransition.digest import array_digest, canonical, content_key


@dataclass(frozen=True)
class _Options:
    profile: tuple
    step: float = 1e-4


def _profiles(n=4001):
    """Two profiles that numpy prints alike: the second has a 5 mm dip in the middle."""
    x = np.linspace(0.0, 200.0, n)
    a = 1e-4 * np.sin(x)
    b = a.copy()
    b[n // 2 - 5 : n // 2 + 5] -= 5e-3
    return x, a, b


def test_a_long_array_is_hashed_by_content_not_by_its_shortened_repr():
    x, a, b = _profiles()
    assert repr(_Options((x, a))) == repr(_Options((x, b)))  # the trap
    assert content_key(_Options((x, a))) != content_key(_Options((x, b)))
    assert content_key(_Options((x, a))) == content_key(_Options((x.copy(), a.copy())))


def test_every_field_counts_and_the_type_too():
    x, a, _ = _profiles(10)
    assert content_key(_Options((x, a))) != content_key(_Options((x, a), step=2e-4))
    assert canonical(_Options((x, a)))["__type__"].endswith("_Options")
    assert canonical({"k": np.float64(0.5), 2: np.int64(3)}) == {"k": 0.5, "2": 3}


def test_array_digest_is_the_sha1_of_the_float64_bytes():
    d = array_digest([1, 2, 3])
    assert d["shape"] == [3]
    assert d == array_digest(np.array([1.0, 2.0, 3.0]))
    assert d != array_digest([1.0, 2.0, 3.0 + 1e-15])


def test_an_object_without_visible_content_is_refused():
    with pytest.raises(TypeError, match="no content description"):
        canonical(object())
