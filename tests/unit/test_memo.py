"""base/memo.py: a bounded memo keeps the most recently used entries, never more than its
size."""

from __future__ import annotations

import pytest

from generator.base.memo import Memo


def test_the_least_recently_used_entry_goes_first() -> None:
    memo: Memo[str, int] = Memo(2)
    memo.put("a", 1)
    memo.put("b", 2)
    assert memo.get("a") == 1  # now the most recently used
    memo.put("c", 3)
    assert (memo.get("a"), memo.get("b"), memo.get("c")) == (1, None, 3)
    assert len(memo) == 2


def test_a_new_value_replaces_the_old_one() -> None:
    memo: Memo[str, int] = Memo(3)
    memo.put("a", 1)
    memo.put("a", 5)
    assert memo.get("a") == 5
    assert len(memo) == 1
    memo.clear()
    assert memo.get("a") is None
    assert len(memo) == 0


def test_a_memo_holds_at_least_one_entry() -> None:
    with pytest.raises(ValueError, match="at least one"):
        Memo(0)
