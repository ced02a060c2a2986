"""Sphinx extension: bibliography labels that read like the citations.

The book cites author-year (``[Brisben et al., 1999]``); pybtex's ``alpha``
style labels the bibliography's entries ``[BHJ99]``, and mangles an
organisation author into ``[TexasISLOA194Ad.]``. The ``authoryear`` style
registered here labels each entry as the text cites it (``Brisben et al.
1999``, ``Texas Instruments (SLOA194A) n.d.``) and sorts by author, year and
title. ``_config.yml`` selects it with ``bibtex_default_style``.
"""

from pybtex.plugin import register_plugin
from pybtex.style.formatting.unsrt import Style as UnsrtStyle
from pybtex.style.labels import BaseLabelStyle
from pybtex.style.sorting.author_year_title import SortingStyle


def _last(person):
    return " ".join(str(part) for part in person.rich_prelast_names + person.rich_last_names) \
        .replace("{", "").replace("}", "")


class AuthorYearLabelStyle(BaseLabelStyle):
    """``Last Year``, ``Last and Last Year`` or ``Last et al. Year`` (``n.d.`` without a year)."""

    def format_labels(self, sorted_entries):
        for entry in sorted_entries:
            people = entry.persons.get("author") or entry.persons.get("editor") or []
            names = [_last(p) for p in people]
            if not names:
                who = entry.fields.get("organization", entry.key)
            elif len(names) == 1:
                who = names[0]
            elif len(names) == 2:
                who = f"{names[0]} and {names[1]}"
            else:
                who = f"{names[0]} et al."
            yield f"{who} {entry.fields.get('year', 'n.d.')}"


class AuthorYearSortingStyle(SortingStyle):
    """By author, year and title, an organisation's braces ignored."""

    def sorting_key(self, entry):
        author, year, title = super().sorting_key(entry)
        return author.replace("{", "").replace("}", ""), year, title


class AuthorYearStyle(UnsrtStyle):
    """The ``unsrt`` entries, labelled author-year and sorted by author, year and title."""

    default_label_style = "authoryear"
    default_sorting_style = "authoryear"


def setup(app):
    register_plugin("pybtex.style.labels", "authoryear", AuthorYearLabelStyle)
    register_plugin("pybtex.style.sorting", "authoryear", AuthorYearSortingStyle)
    register_plugin("pybtex.style.formatting", "authoryear", AuthorYearStyle)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
