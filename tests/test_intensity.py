import pytest

from facs_engine.intensity import AURef, LETTERS, from_openface, parse_au_list, parse_au_ref, parse_intensity, to_letter


def test_letters_map_to_fifths():
    assert [parse_intensity(x) for x in "ABCDE"] == [0.2, 0.4, 0.6, 0.8, 1.0]
    assert parse_intensity("c") == 0.6
    assert to_letter(0.61) == "C" and to_letter(0.0) == ""


@pytest.mark.parametrize("bad", [1.5, -0.1, "F", "", True, None])
def test_bad_intensities(bad):
    with pytest.raises(ValueError):
        parse_intensity(bad)


def test_openface_scale():
    assert from_openface(3) == pytest.approx(0.6)
    assert from_openface(7) == 1.0


def test_au_refs():
    assert parse_au_ref("AU12") == (AURef(12), None)
    assert parse_au_ref("L12C") == (AURef(12, "L"), LETTERS["C"])
    assert parse_au_ref("r14a") == (AURef(14, "R"), 0.2)
    assert str(AURef(12, "L")) == "L12" and str(AURef(6)) == "AU6"


def test_inline_lists():
    assert parse_au_list("AU6+AU12C") == {AURef(6): 1.0, AURef(12): 0.6}
    assert parse_au_list("1 + 2 + 5B") == {AURef(1): 1.0, AURef(2): 1.0, AURef(5): 0.4}
    assert parse_au_list("L12:0.35") == {AURef(12, "L"): 0.35}
    for bad in ["AU6+AU6", "smile", "AU12C:0.3", "AU12:2"]:
        with pytest.raises(ValueError):
            parse_au_list(bad)
