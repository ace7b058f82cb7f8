"""The LAMMPS side that needs no LAMMPS: a contact law as pair_coeff words and back (every law
and part of the registries), the data-file writer's checks, the dump reader on written and on
broken files."""
import itertools

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import bulk, lammps

NORMALS = [mc.LinearSpringDashpot(k=100.0, gamma=0.002, fa=1e-4, kc_adh=10.0, non_contact="reversible"),
           mc.WaltonBraun(k1=100.0, k2=500.0, gamma=0.002),
           mc.Luding(k1=100.0, kp=500.0, kc=50.0, phi_f=0.05, gamma=0.002, interpolation="sqrt"),
           mc.Hertz(E_star=1e6, A=2e-5, end="overlap")]
TANGENTIAL = [mc.Coulomb(kt=28.6, gamma_t=5e-4, mu=0.5), mc.Mindlin(G_star=4e5, gamma_t=1e-4, mu=0.3)]
ROLLING = [None, mc.LudingRolling(kr=10.0, gamma_r=1e-4, mu_r=0.1, length="2a*")]
TORSION = [None, mc.LudingTorsion(ko=10.0, gamma_o=1e-4, mu_o=0.1), mc.MarshallTwisting()]


def test_every_law_and_part_reads_back_from_its_words():
    seen = set()
    for n, t, r, o in itertools.product(NORMALS, TANGENTIAL, ROLLING, TORSION):
        law = bulk.ContactLaw(n, t, r, o)
        back = bulk.ContactLaw.from_words(law.words)
        assert back == law and back.words == law.words
        seen.add(law.words.split()[0])
    assert seen == set(mc.law_names)


@pytest.mark.parametrize("words, match", [
    ("", "normal law name is expected"),
    ("ludin k1 100", "not one of"),
    ("luding k1 1x0 kp 500 kc 50 phi_f 0.05", "not a number"),
    ("luding k1 100 kp 500 kc 50 phi_f 0.05 k2 3", "no parameter 'k2'"),
    ("luding k1 100 kp 500 kc 50 phi_f 1.5", "phi_f"),
    ("spring_dashpot k 100 k 200", "given twice"),
    ("spring_dashpot k 100 tangential coulomb kt", "has no value"),
    ("spring_dashpot k 100 tangential coulomb kt 1 tangential coulomb kt 2", "given twice"),
    ("spring_dashpot k 100 rolling", "rolling part name is expected"),
    ("spring_dashpot k 100 tangential coulomb kt 0 twisting marshall", "marshall"),
])
def test_bad_words_are_refused_naming_the_rule(words, match):
    with pytest.raises(ValueError, match=match):
        bulk.ContactLaw.from_words(words)


def test_write_data_refuses_bad_input(tmp_path):
    x = np.zeros((2, 3))
    with pytest.raises(ValueError, match="positions"):
        lammps.write_data(tmp_path / "a", np.zeros((2, 2)), [1e-3, 1e-3], 2000.0)
    with pytest.raises(ValueError, match="radii"):
        lammps.write_data(tmp_path / "a", x, [1e-3, -1e-3], 2000.0)
    with pytest.raises(ValueError, match="velocities"):
        lammps.write_data(tmp_path / "a", x, [1e-3, 1e-3], 2000.0, velocities=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="not finite"):
        lammps.write_data(tmp_path / "a", [[0, 0, np.nan], [1, 0, 0]], [1e-3, 1e-3], 2000.0)


DUMP = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-1 1
-1 1
0 2
ITEM: ATOMS id type x y z
2 1 0.5 0.25 1.0
1 3 -0.5 0.125 1.5
"""


def test_read_dump_sorts_by_id_and_refuses_broken_files(tmp_path):
    p = tmp_path / "dump.atoms"
    p.write_text(DUMP.format(step=0) + DUMP.format(step=100))
    frames = lammps.read_dump(p)
    assert [f.step for f in frames] == [0, 100]
    assert np.array_equal(frames[1]["id"], [1, 2]) and np.array_equal(frames[1]["type"], [3, 1])
    assert frames[0].vectors("x", "y")[0].tolist() == [-0.5, 0.125]
    assert frames[0].box == ((-1.0, 1.0), (-1.0, 1.0), (0.0, 2.0))
    with pytest.raises(KeyError, match="vx"):
        frames[0]["vx"]
    text = DUMP.format(step=0)
    for cut in range(1, len(text.splitlines())):  # every truncation: a ValueError naming the line
        p.write_text("\n".join(text.splitlines()[:cut]) + "\n")
        with pytest.raises(ValueError):
            lammps.read_dump(p)
    p.write_text(text.replace("0.5 0.25", "0.5 x"))
    with pytest.raises(ValueError):
        lammps.read_dump(p)
    p.write_text(text.replace("2 1 0.5 0.25 1.0", "2 1 0.5 0.25"))  # a value missing
    with pytest.raises(ValueError, match="values found"):
        lammps.read_dump(p)


def _frame(step, item, names, rows):
    head = f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {item}\n{len(rows)}\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 2\n"
    kind = "ATOMS" if item == "ATOMS" else "ENTRIES"
    return head + f"ITEM: {kind} {' '.join(names)}\n" + "".join(" ".join(map(str, r)) + "\n" for r in rows)


def test_ring_snapshots_read_the_walls_contacts(tmp_path):
    """dump.walls (fix wall/mesocontact's per-atom array: 8 per wall of the ring's 3) becomes
    contact records with second = -1 - wall, as the bulk engine lists them; other columns are refused."""
    import json

    (tmp_path / "setup.json").write_text(json.dumps({"time_step": 1e-5, "geometry": {"rotation_rate": 0.5}}))
    atoms = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "radius", "mass"]
    rows = [[1, 1, 0.3, 0, 0.0009, 0, 0, 0, 0, 0, 0, 0.001, 8e-6], [2, 2, -0.3, 0, 0.5, 0, 0, 0, 0, 0, 0, 0.001, 8e-6]]
    (tmp_path / "dump.atoms").write_text(_frame(0, "ATOMS", atoms, rows))
    (tmp_path / "dump.contacts").write_text(_frame(0, "ENTRIES", [f"c{k}" for k in range(7)], []))
    walls = ["id"] + [f"f_walls[{k}]" for k in range(1, 25)]
    touch = [1] + [0.0] * 24
    touch[1:9] = [0.01, 0.0, 2.0, 0.0, 0.0, -0.0008, 0.0002, 2.0]  # the floor: force, branch, overlap, normal force
    (tmp_path / "dump.walls").write_text(_frame(0, "ATOMS", walls, [touch]))
    (tmp_path / "in.lammps").write_text("")
    c = lammps.ring_snapshots(str(tmp_path))[0]["contacts"]
    assert len(c) == 1 and c["first"][0] == 0 and c["second"][0] == -1
    assert c["force"][0].tolist() == [0.01, 0.0, 2.0] and c["branch"][0].tolist() == [0.0, 0.0, -0.0008]
    assert c["overlap"][0] == 0.0002 and c["normal_force"][0] == 2.0
    (tmp_path / "dump.walls").write_text(_frame(0, "ATOMS", walls[:-1], [touch[:-1]]))
    with pytest.raises(ValueError, match="columns"):
        lammps.ring_snapshots(str(tmp_path))
