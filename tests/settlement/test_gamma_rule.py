"""Gamma by the support: the class steps of Table 4-3 (default) and the log-linear rule
for graded supports, which passes through the class values at the anchors."""

import numpy as np
import pytest
from pydantic import ValidationError

from tracktransition.settlement import VarandasLaw


def test_the_class_steps_are_the_default():
    law = VarandasLaw()
    k = np.array([0.05e9, 0.10e9, 0.12e9, 0.16e9, 0.3e9])
    np.testing.assert_allclose(law.gamma(k, np.ones(5)), [15e-3, 10e-3, 10e-3, 5e-3, 5e-3])


def test_the_log_linear_rule_passes_through_the_anchors():
    law = VarandasLaw(gamma_rule="log-linear")
    k = np.array([0.05e9, 0.075e9, 0.10e9, 0.16e9, 0.3e9])
    np.testing.assert_allclose(law.gamma(k, np.ones(5)), [15e-3, 15e-3, 10e-3, 5e-3, 5e-3])
    # between two anchors, linear in log k: the geometric mean of 0.10 and 0.16 is halfway
    mid = np.sqrt(0.10e9 * 0.16e9)
    assert law.gamma(np.array([mid]), np.ones(1))[0] == pytest.approx(7.5e-3)
    g = law.gamma(np.geomspace(0.05e9, 0.4e9, 50), np.ones(50))
    assert np.all(np.diff(g) <= 0)  # stiffer support, less settlement


def test_both_rules_agree_at_the_moduli_of_the_chapter_6_designs():
    k = np.array([0.10e9, 0.16e9])
    a = VarandasLaw().gamma(k, np.ones(2))
    b = VarandasLaw(gamma_rule="log-linear").gamma(k, np.ones(2))
    np.testing.assert_array_equal(a, b)


def test_the_factor_of_glued_ballast_still_applies():
    law = VarandasLaw(gamma_rule="log-linear")
    assert law.gamma(np.array([0.1e9]), np.array([0.5]))[0] == pytest.approx(5e-3)


def test_anchors_must_increase():
    with pytest.raises(ValidationError, match="anchor"):
        VarandasLaw(gamma_rule="log-linear", soft_anchor=0.2e9)
    with pytest.raises(ValidationError):
        VarandasLaw(gamma_rule="cubic")
