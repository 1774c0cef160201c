"""Kohonen SOM: training organises the map, Eq 1 codes are normalised, Eq 2 decodes."""

import numpy as np
import torch

from tpm.som import SOM, SOMConfig


def ring(n=400, seed=0):
    g = np.random.default_rng(seed)
    a = g.uniform(0, 2 * np.pi, n)
    return torch.tensor(np.stack([np.cos(a), np.sin(a)], 1) * 0.4 + 0.5)


def test_training_organises_and_is_seeded():
    x = ring()
    a = SOM(SOMConfig(rows=6, cols=6, seed=1), 2).fit(x)
    b = SOM(SOMConfig(rows=6, cols=6, seed=1), 2).fit(x)
    torch.testing.assert_close(a.ref, b.ref)
    assert a.quantisation_error(x) < 0.04      # ~36 units along a ring of length 2.5
    assert a.topographic_error(x) < 0.2
    shuffled = SOM(SOMConfig(rows=6, cols=6), 2)
    shuffled.ref.copy_(a.ref[torch.randperm(36, generator=torch.Generator().manual_seed(0))])
    assert shuffled.topographic_error(x) > 0.5   # same vectors, topology destroyed


def test_encode_decode():
    x = ring()
    som = SOM(SOMConfig(rows=8, cols=8, sigma=0.002), 2).fit(x)
    q = som.encode(x)
    assert q.shape == (len(x), 64)
    torch.testing.assert_close(q.sum(1), torch.ones(len(x), dtype=q.dtype))
    err = (som.decode(q) - x).norm(dim=1).mean()
    assert err < 0.05
    # a broad sigma blurs the code toward the map's mean: decoding gets worse
    som.cfg.sigma = 1.0
    assert (som.decode(som.encode(x)) - x).norm(dim=1).mean() > 2 * err


def test_invert_undoes_the_border_pull_of_eq2():
    """Eq 2's weighted mean pulls samples at the map's border toward its interior; the
    maximum-likelihood decode (`SOM.invert`) brings them back out."""
    g = np.random.default_rng(0)
    x = torch.tensor(g.uniform(0.1, 0.9, (2000, 2)))
    som = SOM(SOMConfig(rows=8, cols=8, sigma=0.003), 2).fit(x)
    edge = x[(x - 0.5).abs().max(1).values > 0.38]
    q = som.encode(edge)
    mean_err = (som.decode(q) - edge).norm(dim=1).mean()
    inv_err = (som.invert(q) - edge).norm(dim=1).mean()
    assert inv_err < 0.7 * mean_err
    # the pull is inward: Eq 2 lands nearer the centre than the sample
    assert ((som.decode(q) - 0.5).abs().max(1).values < (edge - 0.5).abs().max(1).values
            ).double().mean() > 0.8
    torch.testing.assert_close(som.invert(q, iters=0), som.decode(q))
