import numpy as np
import pytest

from fusevib.identification.hankel import GramBank, hankel_gram


def explicit_gram(z: np.ndarray, n_blocks: int) -> np.ndarray:
    columns = z.shape[0] - n_blocks + 1
    H = np.vstack([z[i : i + columns].T for i in range(n_blocks)])
    return H @ H.T


@pytest.mark.parametrize(
    ("n_samples", "n_channels", "n_blocks"), [(50, 1, 1), (200, 3, 7), (97, 4, 40)]
)
def test_structured_gram_equals_explicit_block_hankel_product(
    n_samples: int, n_channels: int, n_blocks: int, rng: np.random.Generator
) -> None:
    z = rng.standard_normal((n_samples, n_channels))
    expected = explicit_gram(z, n_blocks)
    assert np.allclose(
        hankel_gram(z, n_blocks), expected, rtol=0, atol=1e-12 * np.abs(expected).max()
    )


def test_gram_rejects_more_blocks_than_samples(rng: np.random.Generator) -> None:
    with pytest.raises(ValueError, match="n_blocks: expected at most 10, got 11"):
        hankel_gram(rng.standard_normal((10, 2)), 11)


def test_gram_bank_gives_the_exact_gram_for_fewer_block_rows(rng: np.random.Generator) -> None:
    records = [rng.standard_normal((120, 2)), rng.standard_normal((90, 2))]
    bank = GramBank(records, 15)
    for n_blocks in (1, 6, 15):
        gram, columns = bank.leading(n_blocks)
        expected = sum(explicit_gram(z, n_blocks) for z in records)
        assert np.allclose(gram, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        assert columns == sum(z.shape[0] - n_blocks + 1 for z in records)
