# Reading and replacing entries of a case deck (.prm), for the bench scripts that run copies of a
# deck with entries changed (friction-scan, validation-campaign). Sourced, not run:
#   source bench/deck-entries.sh
# Entries are named SUBSECTION/ENTRY, top-level subsections only, as the decks write them.

# The deck's own value of SUBSECTION/ENTRY, or nothing.
deck_value() {  # DECK SUBSECTION/ENTRY
  awk -v sub_name="${2%%/*}" -v entry="${2#*/}" '
    $1 == "subsection" { s = $0; sub(/^[ \t]*subsection[ \t]+/, "", s); sub(/[ \t]+$/, "", s); inside = (s == sub_name) }
    $1 == "end" { inside = 0 }
    inside && $1 == "set" {
      line = $0; sub(/^[ \t]*set[ \t]+/, "", line); name = line; sub(/[ \t]*=.*/, "", name)
      if (name == entry) { v = line; sub(/^[^=]*=[ \t]*/, "", v); sub(/[ \t]*#.*/, "", v); print v; exit }
    }' "$1"
}

# The deck with the entries of ASSIGNMENTS ("SUBSECTION/ENTRY=VALUE" lines) set to their values,
# on stdout; an entry the deck does not set is not added.
write_deck() {  # DECK ASSIGNMENTS
  awk -v assignments="$2" '
    BEGIN {
      n = split(assignments, a, "\n")
      for (i = 1; i <= n; ++i) if (a[i] != "") { k = a[i]; sub(/=.*/, "", k); v = a[i]; sub(/^[^=]*=/, "", v); value[k] = v }
    }
    $1 == "subsection" { s = $0; sub(/^[ \t]*subsection[ \t]+/, "", s); sub(/[ \t]+$/, "", s) }
    $1 == "end" { s = "" }
    {
      line = $0
      if ($1 == "set") {
        name = line; sub(/^[ \t]*set[ \t]+/, "", name); sub(/[ \t]*=.*/, "", name)
        if ((s "/" name) in value) line = "  set " name " = " value[s "/" name]
      }
      print line
    }' "$1"
}
