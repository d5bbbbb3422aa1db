"""base/recent.py: a bounded map that forgets the least recently used entry first."""

from __future__ import annotations

from functools import partial

from generator.base.recent import Recent


def test_it_holds_at_most_its_limit_and_forgets_the_least_recently_used() -> None:
    kept: Recent[str, int] = Recent(3)
    for k, name in enumerate("abc"):
        kept.put(name, k)
    assert kept.get("a") == 0  # now the most recently used
    kept.put("d", 3)
    assert len(kept) == 3 and "b" not in kept
    assert [kept.get(n) for n in "acd"] == [0, 2, 3]
    kept.put("c", 20)  # a put of a kept key replaces it and makes it the newest
    kept.put("e", 4)
    assert "a" not in kept and [kept.get(n) for n in "cde"] == [20, 3, 4]


def test_kept_makes_an_entry_only_when_there_is_none() -> None:
    made: list[str] = []
    kept: Recent[str, str] = Recent(2)

    def make(name: str) -> str:
        made.append(name)
        return name.upper()

    assert [kept.kept(n, partial(make, n)) for n in "aab"] == ["A", "A", "B"]
    assert made == ["a", "b"]
    kept.kept("c", lambda: make("c"))  # forgets a, the least recently used
    assert kept.kept("a", lambda: make("a")) == "A" and made == ["a", "b", "c", "a"]
    kept.clear()
    assert len(kept) == 0 and kept.get("a") is None


def test_take_lends_an_entry_out_until_it_is_put_back() -> None:
    pool: Recent[str, list[int]] = Recent(2)
    lent = [1]
    pool.put("a", lent)
    assert pool.take("a") is lent and pool.take("a") is None and len(pool) == 0
    pool.put("a", lent)
    pool.put("b", [2])
    pool.put("c", [3])  # a full pool forgets its least recently used entry
    assert pool.values() == [[2], [3]] and pool.take("a") is None
