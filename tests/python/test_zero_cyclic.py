"""A pitch command given by its collective alone: zero cyclic, as `swash ik
--collective` alone, for the three-point and the harmonic mixer; the (3,)
array rule; the messages for the ambiguous shapes."""

import json
import os
import subprocess

import numpy as np
import pytest

import swashplate as sp


def test_a_collective_alone_means_zero_cyclic_as_the_command_line():
    # mix(0.1) is the level plate at collective 0.1 rad: az0 = az90 = collective, bit for bit
    np.testing.assert_array_equal(sp.mix(0.1), sp.mix(0.1, 0.1, 0.1))
    np.testing.assert_array_equal(sp.plate_pose(0.1), sp.plate_pose(0.1, 0.1, 0.1))
    assert np.abs(sp.plate_pose(0.1)[1:]).max() < 2e-15  # level (measured 2.6e-16)
    # `swash ik --collective 0.1` (its harmonic command with zero cyclic) gives the same angles
    out = subprocess.run([os.environ["SWASHPLATE_SWASH"], "ik", "--collective", "0.1"], capture_output=True,
                         text=True, check=True).stdout
    np.testing.assert_allclose(sp.mix(0.1), json.loads(out)["phi"], rtol=0, atol=1e-12)
    # the harmonic mixer's cyclic defaults to 0: alone, or either one given
    np.testing.assert_array_equal(sp.mix_harmonic(0.1), sp.mix_harmonic(0.1, 0.0, 0.0))
    np.testing.assert_array_equal(sp.mix_harmonic(0.1, lateral=0.02), sp.mix_harmonic(0.1, 0.02, 0.0))
    np.testing.assert_array_equal(sp.mix_harmonic(0.1, longitudinal=0.02), sp.mix_harmonic(0.1, 0.0, 0.02))
    np.testing.assert_allclose(sp.mix_harmonic(0.1), sp.mix(0.1), rtol=0, atol=1e-12)
    # a (3,) array alone is one command, never three collectives
    np.testing.assert_array_equal(sp.mix(np.array([0.1, 0.05, 0.02])), sp.mix(0.1, 0.05, 0.02))
    # a batch of collectives with zero cyclic: give the cyclic arguments
    c = np.array([0.0, 0.05, 0.1])
    np.testing.assert_array_equal(sp.mix(c, c, c)[2], sp.mix(0.1))
    np.testing.assert_array_equal(sp.mix_harmonic(c, lateral=0)[2], sp.mix_harmonic(0.1))
    with pytest.raises(sp.InputError, match=r"got shape \(2,\); for an array of collectives with zero cyclic give "
                                            r"az0 and az90 equal to them"):
        sp.mix(np.array([0.1, 0.2]))
    with pytest.raises(sp.InputError, match="give lateral=0"):
        sp.mix_harmonic(np.array([0.1, 0.2]))
    with pytest.raises(TypeError, match="needs both az0 and az90"):
        sp.mix(0.1, 0.1)
    # the range check still names the collective
    with pytest.raises(sp.InputError, match="collective: 6 rad"):
        sp.mix(6)
