"""TriMap (Amid and Warmuth, "TriMap: Large-scale Dimensionality Reduction Using Triplets",
arXiv:1910.00204): an embedding in 2-D that keeps the order of distances within triplets
(i, j, k), "i is nearer to j than to k", each weighted by how much nearer. Written from the
paper's description; what it does, step by step:

1. Distances are scaled per point: d2(i, j) / (sigma_i sigma_j), sigma_i the mean distance from
   i to its 4th to 6th nearest neighbours (so that dense and sparse regions count alike).
2. Triplets: for each point i, each of its n_inliers nearest neighbours j (by the scaled
   distance) with n_outliers points k drawn at random among those that are not its neighbours;
   and n_random triplets of two random points, ordered by the scaled distance.
3. Weights: w = d2s(i, k) - d2s(i, j), shifted to be >= 0, divided by their maximum and
   tempered with the log of temperature 0.5, log_t(1 + 500 w) (the paper's tempered log keeps the
   largest weights from dominating); the random triplets' weights are scaled by 0.1.
4. Loss: the sum of w * s_ik / (s_ij + s_ik), s_ab = 1 / (1 + |y_a - y_b|^2) the heavy-tailed
   similarity in the embedding: small when i is nearer j than k.
5. Optimisation: full-batch gradient descent from the 2-D PCA of the data scaled to 0.01, with
   momentum 0.5 (0.8 after 250 iterations) and per-coordinate gains (delta-bar-delta: +0.2 when
   the gradient keeps its sign against the last step, x0.8 when it flips, at least 0.01), 400
   iterations, step 0.1 x points / triplets per unit weight.

Nearest neighbours come from scikit-learn (exact, ball tree). Differences from the published
implementation: it uses approximate neighbours (Annoy) and more candidate neighbours before
rescaling; this one is exact, which changes the triplets slightly, not the method.
"""

import numpy as np
from sklearn.decomposition import PCA
from sklearn.neighbors import NearestNeighbors

RANDOM_WEIGHT_SCALE = 0.1
WEIGHT_ADJUST = 500.0
TEMPERATURE = 0.5
PCA_SCALE = 0.01
MOMENTUM, FINAL_MOMENTUM, MOMENTUM_SWITCH = 0.5, 0.8, 250
GAIN_INCREASE, GAIN_DAMP, MIN_GAIN = 0.2, 0.8, 0.01


def _tempered_log(x, t=TEMPERATURE):
    return (np.power(x, 1.0 - t) - 1.0) / (1.0 - t)


def _triplets(X, n_inliers, n_outliers, n_random, rng):
    """(triplets (T x 3) of indices, weights (T))."""
    n = len(X)
    neighbours = min(n - 1, max(n_inliers, 6))
    distances, index = NearestNeighbors(n_neighbors=neighbours + 1).fit(X).kneighbors(X)
    distances, index = distances[:, 1:], index[:, 1:]  # without the point itself
    sigma = np.maximum(distances[:, 3:6].mean(axis=1) if neighbours >= 6 else distances.mean(axis=1), 1e-10)

    def scaled(i, j):
        return np.sum((X[i] - X[j]) ** 2, axis=1) / (sigma[i] * sigma[j])

    # The nearest by the scaled distance among the candidates.
    candidates = index
    order = np.argsort(scaled(np.repeat(np.arange(n), neighbours), candidates.ravel()).reshape(n, neighbours), axis=1)
    inliers = np.take_along_axis(candidates, order, axis=1)[:, :n_inliers]
    i = np.repeat(np.arange(n), n_inliers * n_outliers)
    j = np.repeat(inliers.ravel(), n_outliers)
    k = rng.integers(0, n, size=len(i))
    bad = np.ones(len(i), dtype=bool)
    for _ in range(20):  # outliers: not i, not one of i's neighbours (redrawn until none is)
        bad[bad] = (k[bad] == i[bad]) | (candidates[i[bad]] == k[bad, None]).any(axis=1)
        if not bad.any():
            break
        k[bad] = rng.integers(0, n, size=int(bad.sum()))
    weights = scaled(i, k) - scaled(i, j)
    triplets = np.stack([i, j, k], axis=1)
    if n_random > 0:
        ri = np.repeat(np.arange(n), n_random)
        rj, rk = rng.integers(0, n, size=len(ri)), rng.integers(0, n, size=len(ri))
        keep = (rj != ri) & (rk != ri) & (rj != rk)
        ri, rj, rk = ri[keep], rj[keep], rk[keep]
        dj, dk = scaled(ri, rj), scaled(ri, rk)
        swap = dj > dk
        rj[swap], rk[swap] = rk[swap], rj[swap].copy()
        random_weights = np.abs(dk - dj)
        triplets = np.concatenate([triplets, np.stack([ri, rj, rk], axis=1)])
        weights = np.concatenate([weights, random_weights])
        is_random = np.concatenate([np.zeros(len(i), bool), np.ones(len(ri), bool)])
    else:
        is_random = np.zeros(len(i), bool)
    weights = weights - min(weights.min(), 0.0)
    weights = weights / max(weights.max(), 1e-12)
    weights = _tempered_log(1.0 + WEIGHT_ADJUST * weights)
    weights[is_random] *= RANDOM_WEIGHT_SCALE
    return triplets, weights


def _loss_and_gradient(Y, triplets, weights):
    i, j, k = triplets.T
    yij, yik = Y[i] - Y[j], Y[i] - Y[k]
    a = 1.0 / (1.0 + np.sum(yij ** 2, axis=1))  # s_ij
    b = 1.0 / (1.0 + np.sum(yik ** 2, axis=1))  # s_ik
    loss = weights * b / (a + b)
    # d(b / (a + b)) = (a db - b da) / (a + b)^2, with da/dy_i = -2 a^2 yij and db/dy_i = -2 b^2 yik
    scale = weights / (a + b) ** 2
    gj = (scale * b * 2 * a * a)[:, None] * (-yij)
    gk = (scale * a * 2 * b * b)[:, None] * yik
    gi = (scale * b * 2 * a * a)[:, None] * yij - (scale * a * 2 * b * b)[:, None] * yik
    gradient = np.zeros_like(Y)
    for d in range(Y.shape[1]):
        gradient[:, d] = (np.bincount(i, gi[:, d], len(Y)) + np.bincount(j, gj[:, d], len(Y))
                          + np.bincount(k, gk[:, d], len(Y)))
    return float(loss.sum()), gradient


def trimap(X, n_inliers=10, n_outliers=5, n_random=3, n_iters=400, seed=0, learning_rate=0.1):
    """The TriMap embedding (n x 2) of X (n x d); the same seed gives the same embedding."""
    X = np.asarray(X, dtype=np.float64)
    if X.ndim != 2 or len(X) < 8:
        raise ValueError(f"trimap: needs a matrix of at least 8 points, got shape {X.shape}")
    rng = np.random.default_rng(seed)
    X = X - X.mean(axis=0)
    if X.shape[1] > 100:
        X = PCA(n_components=100, random_state=seed).fit_transform(X)
    triplets, weights = _triplets(X, n_inliers, n_outliers, n_random, rng)
    Y = PCA(n_components=min(2, X.shape[1]), random_state=seed).fit_transform(X)
    if Y.shape[1] < 2:  # one-dimensional data (a single action): a second coordinate from noise
        Y = np.hstack([Y, 1e-4 * Y.std() * rng.normal(size=(len(Y), 1))])
    Y = PCA_SCALE * Y / max(Y[:, 0].std(), 1e-12)
    step = learning_rate * len(X) / len(triplets)
    update, gain = np.zeros_like(Y), np.ones_like(Y)
    for iteration in range(n_iters):
        momentum = MOMENTUM if iteration < MOMENTUM_SWITCH else FINAL_MOMENTUM
        _, gradient = _loss_and_gradient(Y + momentum * update, triplets, weights)
        same_sign = np.sign(gradient) == np.sign(update)  # the step goes against the gradient: slow down
        gain = np.where(same_sign, gain * GAIN_DAMP, gain + GAIN_INCREASE)
        gain = np.maximum(gain, MIN_GAIN)
        update = momentum * update - step * gain * gradient
        Y = Y + update
    return Y
