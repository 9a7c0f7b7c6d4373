# helptext.awk - reads one `ambkit help [COMMAND]` text (stdin) and writes, by mode:
#   -v mode=man   the man page body (roff, man macros): NAME, SYNOPSIS, DESCRIPTION,
#                 OPTIONS, EXAMPLES and any other section of the text, EXIT STATUS;
#                 also -v page=ambkit-identify -v summary="one line"
#                 [-v exit_status="0 done, ..."] (the EXIT STATUS section when the text
#                 has no "Exit:" line of its own)
#   -v mode=comp  the command's completion words, one kind a line:
#                 "opts -o --output ...", "vals --method match fit both",
#                 "args orbit waterfall ..." (values of the first argument)
# Run by scripts/docgen/gen-docs.sh at build time; POSIX awk (mawk, gawk).
#
# The help texts share one layout (src/commands.h): usage lines first (continuations
# indented), then blocks separated by blank lines. A line at column 0 that ends in ':'
# and is followed by an indented line, after a blank or an indented line, is a section
# header ("options:", "examples:", "Methods (RIG mode):"). Other column-0 lines are
# paragraphs (filled). An indented block is a list of terms ("  --revs N   text": the
# text after two spaces or at the block's common column; more indented lines continue
# the item, and those deeper than the item's text continue the term), or, when no item
# has a text, or under "examples:", lines shown as they are.

function indent_of(s) { match(s, /^ */); return RLENGTH }
function trim(s) { sub(/^ +/, "", s); sub(/ +$/, "", s); return s }
function emit(s) { if (mode == "man") print s }

# Plain text to roff: backslashes, minus signs, control characters at a line's start,
# UTF-8 characters as \[uXXXX] (groff reads bytes).
function esc(s) {
    gsub(/\\/, "\\e", s)
    gsub(/-/, "\\-", s)
    if (s ~ /^[.']/)
        s = "\\&" s
    return utf8_esc(s)
}

function utf8_esc(s,    out, i, b, k, code, len) {
    if (s !~ /[\200-\377]/) return s
    if (!("A" in BYTE)) for (k = 1; k < 256; k++) BYTE[sprintf("%c", k)] = k
    out = ""; len = length(s)
    for (i = 1; i <= len; i++) {
        b = BYTE[substr(s, i, 1)]
        if (b < 192) { out = out (b < 128 ? substr(s, i, 1) : "?"); continue }
        k = b >= 240 ? 3 : b >= 224 ? 2 : 1
        code = b % (b >= 240 ? 8 : b >= 224 ? 16 : 32)
        for (; k > 0 && i < len; k--) code = code * 64 + BYTE[substr(s, ++i, 1)] % 64
        out = out sprintf("\\[u%04X]", code)
    }
    return out
}

function bold(s) { return "\\fB" esc(s) "\\fR" }
function ital(s) { return "\\fI" esc(s) "\\fR" }

# A list term in roff: options bold and their arguments italic ("-o, --output FILE"),
# else the first word bold ("orbit RIG LOG [--speed S]").
function term_roff(s,    n, w, i, out, t, tail) {
    n = split(s, w, / +/)
    out = ""
    for (i = 1; i <= n; i++) {
        t = w[i]; tail = ""
        if (t ~ /,$/) { tail = ","; t = substr(t, 1, length(t) - 1) }
        if (s ~ /^-/)
            t = (t ~ /^-/) ? bold(t) : ital(t)
        else
            t = (i == 1) ? bold(t) : esc(t)
        out = out (i > 1 ? " " : "") t tail
    }
    return out
}

function add_opt(o) { if (!(o in seen_opt)) { seen_opt[o] = 1; opts = opts " " o } }

# The options a usage line or a term names: "[--method match|fit|both]" gives --method
# and its values, "--kp[-r|-s] K" gives --kp, --kp-r and --kp-s, "-o, --output" both.
function scan_opts(s,    n, w, i, t, o, alt, na, k, v) {
    n = split(s, w, / +/)
    for (i = 1; i <= n; i++) {
        t = w[i]
        sub(/^[[(]+/, "", t)
        if (t !~ /^--?[A-Za-z0-9]/) continue
        match(t, /^--?[A-Za-z0-9][-A-Za-z0-9]*/)
        o = substr(t, 1, RLENGTH)
        if (o ~ /^-[A-Za-z0-9][A-Za-z0-9]/) continue  # a word like -x1, not an option
        t = substr(t, RLENGTH + 1)
        add_opt(o)
        if (t ~ /^\[-[-A-Za-z0-9|]*\]/) {
            na = split(substr(t, 2, index(t, "]") - 2), alt, "|")
            for (k = 1; k <= na; k++) add_opt(o alt[k])
        }
        if (i < n) {
            v = w[i + 1]
            sub(/[])]+$/, "", v)
            if (v ~ /^[a-z][a-z0-9-]*(\|[a-z][a-z0-9-]*)+$/) {
                na = split(v, alt, "|")
                for (k = 1; k <= na; k++)
                    if (index(vals[o] " ", " " alt[k] " ") == 0) vals[o] = vals[o] " " alt[k]
                if (!(o in val_order)) { val_order[o] = 1; val_opts = val_opts " " o }
            }
        }
    }
}

function section(name) {
    if (name ~ /^examples?$/) { emit(".SH EXAMPLES"); in_examples = 1; return }
    if (name ~ /^(options|commands)( |$)/) { emit(".SH " esc(toupper(name))); in_examples = 0; return }
    emit(".SS \"" esc(toupper(substr(name, 1, 1)) substr(name, 2)) "\"")
}

function need_description() {
    if (!described) { emit(".SH DESCRIPTION"); described = 1 }
}

function block_indent(a, b,    i, base) {
    base = indent_of(L[a])
    for (i = a + 1; i <= b; i++)
        if (indent_of(L[i]) < base) base = indent_of(L[i])
    return base
}

# Lines a..b as they are, indented relative to the block.
function verbatim(a, b,    i, base) {
    base = block_indent(a, b)
    emit(".PP"); emit(".RS 4"); emit(".nf")
    for (i = a; i <= b; i++)
        emit(esc(substr(L[i], base + 1)))
    emit(".fi"); emit(".RE")
}

# Split an item line at its text: two spaces after the term, else the block's text
# column dcol; sets TERM and DESC.
function split_item(s, dcol,    body, base, p) {
    base = indent_of(s); body = substr(s, base + 1)
    p = index(body, "  ")
    if (p > 0) { TERM = substr(body, 1, p - 1); DESC = trim(substr(body, p)); return }
    if (dcol > base && length(s) > dcol && substr(s, dcol, 1) == " " && substr(s, dcol + 1, 1) != " ") {
        TERM = trim(substr(s, 1, dcol)); DESC = trim(substr(s, dcol + 1)); return
    }
    TERM = body; DESC = ""
}

# The column where most item lines' text starts (0: none has a text on its line).
function text_column(a, b, base,    i, c, k, cnt, best, col) {
    split("", cnt); best = 0; col = 0
    for (i = a; i <= b; i++) {
        if (indent_of(L[i]) != base) continue
        c = index(substr(L[i], base + 1), "  ")
        if (c == 0) continue
        k = base + c - 1 + indent_of(substr(L[i], base + c))
        if (++cnt[k] > best) { best = cnt[k]; col = k }
    }
    return col
}

# An indented block a..b; args_word: the block lists the values of the first argument.
function list_block(a, b, args_word,    i, j, base, dcol, hasdesc, tm, ds, din, indesc, next_item, w) {
    base = block_indent(a, b)
    dcol = text_column(a, b, base)
    hasdesc = 0
    for (i = a; i <= b; i++)
        if (indent_of(L[i]) > base || (indent_of(L[i]) == base && index(substr(L[i], base + 1), "  ")))
            hasdesc = 1
    if (!hasdesc || in_examples) { verbatim(a, b); return }
    for (i = a; i <= b; i = next_item) {
        split_item(L[i], dcol)
        tm = TERM; ds = (DESC != "") ? esc(DESC) : ""; indesc = (DESC != "")
        for (next_item = i + 1; next_item <= b && indent_of(L[next_item]) > base; next_item++) ;
        din = 0
        for (j = i + 1; j < next_item; j++)
            if (din == 0 || indent_of(L[j]) < din) din = indent_of(L[j])
        for (j = i + 1; j < next_item; j++) {
            if (!indesc && indent_of(L[j]) > din) { tm = tm " " trim(L[j]); continue }
            indesc = 1
            ds = ds (ds == "" ? "" : "\n") esc(trim(L[j]))
        }
        emit(".TP"); emit(term_roff(tm))
        if (ds != "") emit(ds)
        scan_opts(tm)
        if (args_word) { split(tm, w, " "); args = args " " w[1] }
    }
}

function synopsis(    i, s, w) {
    emit(".SH SYNOPSIS"); emit(".nf")
    for (i = 1; i <= n && L[i] != ""; i++) {
        s = L[i]
        scan_opts(s)
        if (s ~ /^(usage| *or): /) s = substr(s, index(s, ":") + 2)
        else s = substr(s, 1 + (indent_of(s) < 7 ? indent_of(s) : 7))
        if (s ~ /^ambkit( |$)/) {
            w = s; sub(/ [A-Z[(-].*$/, "", w)
            emit(bold(w) esc(substr(s, length(w) + 1)))
        } else
            emit(esc(s))
    }
    emit(".fi")
    return i
}

# A paragraph from line i; returns the line after it.
function paragraph(i) {
    need_description()
    emit(".PP")
    for (; i <= n && L[i] != "" && indent_of(L[i]) == 0; i++) {
        if (L[i] ~ /^Exit( status)?: /) {
            exit_text = esc(substr(L[i], index(L[i], ":") + 2))
            for (i++; i <= n && L[i] != "" && indent_of(L[i]) == 0; i++)
                exit_text = exit_text "\n" esc(L[i])
            break
        }
        emit(esc(L[i]))
    }
    return i
}

function is_header(i) {
    return L[i] ~ /:$/ && i < n && L[i + 1] != "" && indent_of(L[i + 1]) > 0 &&
           (L[i - 1] == "" || indent_of(L[i - 1]) > 0)
}

{ L[++n] = $0 }

END {
    # the first argument's placeholder (KIND in "usage: ambkit plot KIND ARGS...")
    split(L[1], u, " ")
    first_arg = (u[4] ~ /^[A-Z][A-Z0-9_]*$/) ? u[4] : ""
    emit(".SH NAME"); emit(esc(page) " \\- " esc(summary))
    i = synopsis()
    in_examples = 0; described = 0
    while (i <= n) {
        if (L[i] == "") { i++; continue }
        if (indent_of(L[i]) == 0 && is_header(i)) {
            if (L[i] !~ /^(options|commands|examples?)( |:)/) need_description()
            section(substr(L[i], 1, length(L[i]) - 1))
            described = 1
            i++
        } else if (indent_of(L[i]) == 0) {
            i = paragraph(i)
        } else {
            need_description()
            for (j = i; j + 1 <= n && L[j + 1] != "" && indent_of(L[j + 1]) > 0; j++) ;
            # a list right after a paragraph ending "KIND and its ARGS:" lists the KINDs
            # (or right after a header "kinds:" or "KIND:")
            for (p = i - 1; p > 1 && L[p] == ""; p--) ;
            lead = (indent_of(L[p]) == 0 && !is_header(p)) ? L[p] : ""
            hdr = (indent_of(L[p]) == 0 && is_header(p)) ? tolower(L[p]) : ""
            list_block(i, j, first_arg != "" &&
                       ((lead ~ /:$/ && (" " lead " ") ~ (" " first_arg " ")) ||
                        hdr == tolower(first_arg) ":" || hdr == tolower(first_arg) "s:"))
            i = j + 1
        }
    }
    # the paragraph from an "Exit:" line on, else the given text, at the end
    if (exit_text == "" && exit_status != "") exit_text = esc(exit_status)
    if (exit_text != "") { emit(".SH \"EXIT STATUS\""); emit(exit_text) }
    if (mode == "comp") {
        print "opts" opts
        nv = split(val_opts, vo, " ")
        for (k = 1; k <= nv; k++) print "vals " vo[k] vals[vo[k]]
        if (args != "") print "args" args
    }
}
