"""Base (minimal) parameters by Gautier's QR method."""

from __future__ import annotations

import numpy as np
import pytest

from fjdsc.model.base_parameters import compute_base_parameters


@pytest.mark.parametrize("name, count", [("paper", 6), ("ur5", 36), ("panda", 43)])
def test_base_parameter_count(base_sets, name, count):
    """The base set has 6 (paper arm), 36 (UR5) and 43 (Panda, fingers locked) parameters."""
    assert base_sets[name].count == count


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_base_regressor_reproduces_full_regressor(arms, base_sets, rng, name):
    """Y_b β equals Y θ on random states never used to find the base set."""
    arm, base = arms[name], base_sets[name]
    theta = arm.standard_parameters()
    for _ in range(10):
        q, dq, v, a = (rng.uniform(-3, 3, arm.n) for _ in range(4))
        Y = arm.regressor(q, dq, v, a)
        np.testing.assert_allclose(base.base_regressor(Y) @ base.nominal, Y @ theta, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", ["paper", "ur5", "panda"])
def test_base_columns_identifiable(arms, base_sets, rng, name):
    """The base regressor stacked over random states has full column rank (β is identifiable)."""
    arm, base = arms[name], base_sets[name]
    rows = [base.base_regressor(arm.regressor(*(rng.uniform(-3, 3, arm.n) for _ in range(4)))) for _ in range(40 * arm.n)]
    assert np.linalg.matrix_rank(np.vstack(rows)) == base.count


@pytest.mark.parametrize("name", ["paper", "ur5"])
def test_beta_is_linear_in_standard_parameters(arms, base_sets, rng, name):
    """β(θ) = θ_b + K_d θ_d reproduces Y θ for any θ, not just the URDF's."""
    arm, base = arms[name], base_sets[name]
    theta = rng.standard_normal(arm.n_standard_parameters)
    q, dq, v, a = (rng.uniform(-3, 3, arm.n) for _ in range(4))
    Y = arm.regressor(q, dq, v, a)
    np.testing.assert_allclose(base.base_regressor(Y) @ base.from_standard(theta), Y @ theta, rtol=1e-9, atol=1e-9)


def test_paper_arm_base_set_is_the_papers(base_sets):
    """The paper arm's base set is (mx1 + 0.3 m2, my1, Izz1 + 0.09 m2, mx2, my2, Izz2), in the paper's order."""
    assert base_sets["paper"].expressions() == ["mx1 + 0.3*m2", "my1", "Izz1 + 0.09*m2", "mx2", "my2", "Izz2"]


def test_paper_arm_beta_matches_paper_theta1(base_sets):
    """β matches the paper's θ1 = (2.84, 0, 0.766, 0.9331, 0, 0.2197) where the paper's link data agree."""
    beta = base_sets["paper"].nominal
    np.testing.assert_allclose(beta[1:], [0.0, 0.766, 0.9331, 0.0, 0.2197], atol=6e-4)
    # The paper prints 2.84 for the first entry; its own data give m1 p_c1x + 0.3 m2.
    assert beta[0] == pytest.approx(6.07 * 0.169 + 0.3 * 5.76, rel=1e-12)


def test_base_set_does_not_depend_on_seed(paper_arm):
    """Two seeds give the same base columns and β (to round-off)."""
    a, b = compute_base_parameters(paper_arm, seed=1), compute_base_parameters(paper_arm, seed=2)
    np.testing.assert_array_equal(a.columns, b.columns)
    np.testing.assert_allclose(a.nominal, b.nominal, atol=1e-10)
