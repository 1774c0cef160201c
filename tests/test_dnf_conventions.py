"""The DNF toolkits' conventions in `dnf/` (cosivina, cedar): circular and non-circular
boundaries, normalised kernels, a cutoff of the local terms that leaves the global inhibition
everywhere, and the update order; with them a 1-D field follows the trajectory of cosivina's
NeuralField + LateralInteractions1D + GaussStimulus1D to 1e-9 in float64.

The reference below is written from cosivina's MATLAB source (elements/NeuralField.m,
LateralInteractions1D.m, GaussStimulus1D.m, mathTools/gaussNorm.m, circularGauss.m,
base/Simulator.m): elements stepped in the order added (the field, then its stimulus, then its
interactions), so the interactions' output, zero at init, reaches the field one step late.
"""

import math

import numpy as np
import pytest
import torch

from dnf import Architecture, ArchitectureConfig, FieldConfig, KernelConfig


def cosivina_1d(n, tau, h, beta, dt, sigma_exc, a_exc, sigma_inh, a_inh, a_global, circular,
                normalized, cutoff_factor, stim_sigma, stim_amp, stim_pos, steps):
    """cosivina's Simulator with NeuralField('u', n, tau, h, beta), GaussStimulus1D('s', n,
    stim_sigma, stim_amp, stim_pos, circular, false) and LateralInteractions1D('u -> u', n,
    sigma_exc, a_exc, sigma_inh, a_inh, a_global, circular, normalized, cutoff_factor),
    added in that order; returns the activation after each step (steps, n)."""
    x = np.arange(1, n + 1, dtype=float)                 # MATLAB's 1 : size
    if circular:                                          # circularGauss, mode 'min'
        d = np.abs(x - (np.mod(stim_pos - 1, n) + 1))
        stim = np.exp(-0.5 * np.minimum(d, n - d) ** 2 / stim_sigma ** 2)
    else:
        stim = np.exp(-0.5 * (x - stim_pos) ** 2 / stim_sigma ** 2)
    stim = stim_amp * stim
    reach = cutoff_factor * max((a_exc != 0) * sigma_exc, (a_inh != 0) * sigma_inh)
    if circular:
        left = min(math.ceil(reach), (n - 1) // 2)
        right = min(math.ceil(reach), math.ceil((n - 1) / 2))
        ext = np.r_[np.arange(n - right, n), np.arange(n), np.arange(left)]
    else:
        left = right = min(math.ceil(reach), n - 1)
    r = np.arange(-left, right + 1, dtype=float)

    def g(sigma):
        v = np.exp(-0.5 * r ** 2 / sigma ** 2)
        return v / v.sum() if normalized and v.any() else v

    kernel = a_exc * g(sigma_exc) - a_inh * g(sigma_inh)
    act = np.zeros(n) + h
    lat = np.zeros(n)
    out = []
    for _ in range(steps):
        act = act + dt / tau * (-act + h + (0 + stim + lat))   # the field's inputs, in order
        f = 1 / (1 + np.exp(-beta * act))
        full = f.sum()
        if circular:   # conv2(1, kernel, input(extIndex), 'valid')
            lat = np.convolve(f[ext], kernel, "valid") + a_global * full
        else:          # conv2(1, kernel, input, 'same')
            lat = np.convolve(f, kernel)[left:left + n] + a_global * full
        out.append(act)
    return np.array(out)


def ours_1d(n, tau, h, beta, dt, sigma_exc, a_exc, sigma_inh, a_inh, a_global, circular,
            normalized, cutoff_factor, stim_sigma, stim_amp, stim_pos, steps):
    """The same field in `dnf`: cosivina's neuron at position p (1-based) is ours at p - 0.5
    (neurons sit at the centres of their cells), its global amplitude is our -w_inhib."""
    kernel = KernelConfig(kind="mexican_hat", A=a_exc, sigma=sigma_exc, A_inh=a_inh,
                          sigma_inh=sigma_inh, w_inhib=-a_global, normalized=normalized,
                          cutoff_factor=cutoff_factor)
    cfg = ArchitectureConfig(name="cosivina", dt=dt, order="cosivina", fields=[FieldConfig(
        name="u", size=n, tau=tau, h=h, beta=beta, kernel=kernel, circular=circular)])
    arch = Architecture(cfg, dtype=torch.float64)
    arch.set_input("s", f"u@{stim_pos - 0.5}", stim_amp, sigma=stim_sigma)
    return arch.run(steps)["u"]


# a self-stabilised peak driven by a localised input, on fields of 100 neurons
CASES = {
    "cosivina defaults: circular, normalized, cutoff 5 sigma":
        dict(circular=True, normalized=True, cutoff_factor=5.0, sigma_exc=5.0, a_exc=20.0,
             sigma_inh=12.5, a_inh=15.0, a_global=-0.2, stim_pos=97.0),
    "non-circular, not normalized, local terms cut at 2 sigma":
        dict(circular=False, normalized=False, cutoff_factor=2.0, sigma_exc=3.0, a_exc=1.2,
             sigma_inh=8.0, a_inh=0.4, a_global=-0.05, stim_pos=96.0),
    "circular, a kernel wider than the field":
        dict(circular=True, normalized=True, cutoff_factor=5.0, sigma_exc=4.0, a_exc=15.0,
             sigma_inh=20.0, a_inh=10.0, a_global=-0.1, stim_pos=2.0),
    "non-circular, normalized, no inhibitory Gaussian":
        dict(circular=False, normalized=True, cutoff_factor=3.0, sigma_exc=4.0, a_exc=12.0,
             sigma_inh=10.0, a_inh=0.0, a_global=-0.3, stim_pos=50.0),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_field_follows_cosivinas_trajectory_to_1e9(case):
    p = dict(n=100, tau=10.0, h=-5.0, beta=4.0, dt=1.0, stim_sigma=3.0, stim_amp=7.0,
             steps=400, **CASES[case])
    ref, ours = cosivina_1d(**p), ours_1d(**p)
    assert ref[-1].max() > 0            # a peak formed: the trajectory is not the resting level
    assert np.abs(ours - ref).max() < 1e-9


def test_the_update_order_is_euler_from_the_current_state_and_cosivinas_start_differs():
    """order euler: u(1) = u(0) + dt/tau (-u(0) + h + s + lateral(f(u(0)))); order cosivina:
    the first step has no lateral input, the later ones the same rule."""
    def arch(order):
        cfg = ArchitectureConfig(dt=1.0, order=order, fields=[FieldConfig(
            name="u", size=30, tau=10.0, h=-1.0, beta=2.0,
            kernel=KernelConfig(A=2.0, sigma=2.0, w_inhib=0.1))])
        a = Architecture(cfg, dtype=torch.float64)
        a.set_input("s", "u@15", 2.0)
        return a
    a, c = arch("euler"), arch("cosivina")
    u0 = a.u.clone()
    f0 = a.output(u0)
    lateral = f0 @ a.banks[0].kernel
    s = a.S_ext
    a.step()
    c.step()
    assert torch.allclose(a.u, u0 + 0.1 * (-u0 + -1.0 + s + lateral), rtol=0, atol=1e-12)
    assert torch.allclose(c.u, u0 + 0.1 * (-u0 + -1.0 + s), rtol=0, atol=1e-12)
    u1 = c.u.clone()
    c.step()
    assert torch.allclose(c.u, u1 + 0.1 * (-u1 + -1.0 + s + c.output(u1) @ c.banks[0].kernel),
                          rtol=0, atol=1e-12)


def test_a_circular_field_wraps_its_kernel_and_inputs_and_a_bounded_one_does_not():
    k = KernelConfig(A=2.0, sigma=2.0, w_inhib=0.0)
    xy = FieldConfig(size=20).coords()
    ring, line = k.matrix_at(xy, (20,)), k.matrix_at(xy)
    assert ring[0, 19] == pytest.approx(2.0 * math.exp(-1 / 8))     # neighbours round the ring
    assert line[0, 19] == pytest.approx(2.0 * math.exp(-19 ** 2 / 8))
    assert np.allclose(ring, ring.T) and np.allclose(ring.sum(0), ring[:, 0].sum())  # no edge
    assert line[:, 0].sum() < line[:, 10].sum()                       # the edge has fewer
    for circular, far_side in ((True, 1.0), (False, 0.0)):
        cfg = ArchitectureConfig(fields=[FieldConfig(name="u", size=20, circular=circular)])
        a = Architecture(cfg, dtype=torch.float64)
        a.set_input("s", "u@0.5", 1.0, sigma=1.0)
        assert float(a.S_ext[19]) == pytest.approx(far_side * math.exp(-0.5), abs=1e-12)


def test_a_2d_circular_field_is_a_torus():
    k = KernelConfig(A=1.0, sigma=1.5, w_inhib=0.0)
    f = FieldConfig(shape=[6, 8], circular=True)
    w = k.matrix_at(f.coords(), f.periods())
    corner, opposite = 0, 6 * 8 - 1                  # (0, 0) and (5, 7): one step diagonally
    assert w[corner, opposite] == pytest.approx(math.exp(-2 / (2 * 1.5 ** 2)))


def test_a_normalized_kernel_sums_to_its_amplitude_and_a_plain_one_peaks_at_it():
    xy = FieldConfig(size=101).coords()
    norm = KernelConfig(A=5.0, sigma=4.0, w_inhib=0.0, normalized=True, cutoff_factor=5.0)
    plain = KernelConfig(A=5.0, sigma=4.0, w_inhib=0.0)
    assert norm.matrix_at(xy, (101,))[:, 50].sum() == pytest.approx(5.0, rel=1e-12)
    assert plain.matrix_at(xy)[50, 50] == 5.0


def test_cutoff_factor_cuts_the_local_terms_and_keeps_the_global_inhibition():
    xy = FieldConfig(size=60).coords()
    cut = KernelConfig(A=3.0, sigma=2.0, w_inhib=0.25, cutoff_factor=2.5).matrix_at(xy)
    whole = KernelConfig(A=3.0, sigma=2.0, w_inhib=0.25, cutoff=5.0).matrix_at(xy)
    row = cut[30]
    reach = math.ceil(2.5 * 2.0)                                      # 5 neurons
    assert row[30 + reach] == pytest.approx(3.0 * math.exp(-reach ** 2 / 8) - 0.25)
    assert np.all(row[30 + reach + 1:] == -0.25) and np.all(row[:30 - reach] == -0.25)
    assert np.all(whole[30, 30 + 6:] == 0.0)                          # `cutoff`: all of it
    assert np.array_equal(
        KernelConfig(A=3.0, sigma=2.0, w_inhib=0.25).matrix_at(xy),
        KernelConfig(A=3.0, sigma=2.0, w_inhib=0.25).w(np.abs(xy - xy.T)))  # plain: as before


def test_bad_conventions_are_named():
    cfg = ArchitectureConfig(order="matlab", fields=[FieldConfig(
        name="u", kernel=KernelConfig(cutoff_factor=-1.0))])
    problems = cfg.validate()
    assert "order must be one of euler, cosivina, got 'matlab'" in problems
    assert "field u: kernel cutoff_factor must be >= 0, got -1.0" in problems
