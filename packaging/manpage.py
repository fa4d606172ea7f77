#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes a program's man page from its own --help text, so the page never drifts from the code.

    manpage.py cli PROGRAM OUTPUT.1   # recolab-cli: the overview, then every command's `CMD --help`
    manpage.py gui PROGRAM OUTPUT.1   # recolab: its --help (Qt's format)

Only the program's standard output is read (nothing it logs on stderr can end up in the page). Options,
commands and arguments become tagged paragraphs; the rest is kept as paragraphs. The date is taken from
SOURCE_DATE_EPOCH when set (reproducible builds), else today.
"""
import datetime
import os
import re
import subprocess
import sys

SEE_ALSO = {
    "recolab": "recolab-cli",
    "recolab-cli": "recolab",
}
NAMES = {
    "recolab": "workbench for co-evolving modular robot bodies and brains",
    "recolab-cli": "command line of ReCoLab: evolve, simulate, inspect and export modular robots",
}
# A definition line: two-space indent, a term (an option, command or argument), two or more spaces, text.
ITEM = re.compile(r"^ {2,4}(\S(?:.*?\S)?)(?: {2,}(\S.*))?$")
# The same with one space: option names, then at most one upper-case argument name, then the text.
TIGHT = re.compile(r"^ {2,4}(-[-\w]+(?:, --?[-\w]+)*(?: [A-Z][A-Z0-9_.,:|]*)?) ([a-z(].*)$")
# Indented lines that are commands (kept verbatim as examples); other indented lines are prose.
COMMAND = re.compile(r"^\s+(recolab-cli|recolab|mpirun|srun|sbatch|sqlite3|python3|bash|xvfb-run|\$) ")


def run(program, *args):
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    out = subprocess.run([program, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env,
                         check=True, text=True, timeout=60)
    return out.stdout


def esc(text):
    text = text.replace("\\", "\\e")
    text = text.replace("-", "\\-")
    if text.startswith((".", "'")):
        text = "\\&" + text
    return text


def term(text):
    """An item's term: option names and commands in bold, their arguments in italics."""
    words = []
    for word in text.split(" "):
        if word.startswith("-") or word.islower() and re.fullmatch(r"[a-z0-9-]+,?", word):
            words.append("\\fB" + esc(word) + "\\fR")
        else:
            words.append("\\fI" + esc(word) + "\\fR")
    return " ".join(words)


def body(lines):
    """Help text (after the usage line) as roff: items as .TP, paragraphs as .PP, headings bold."""
    out = []
    lines = list(lines)
    desc_col = None  # column where the current item's description starts (continuation lines align there)
    para = False
    while lines:
        line = lines.pop(0)
        if not line.strip():
            desc_col = None
            para = False
            continue
        indent = len(line) - len(line.lstrip(" "))
        if desc_col is not None and indent >= max(desc_col - 2, 6):
            out.append(esc(line.strip()))
            continue
        m = ITEM.match(line)
        if m and not m.group(2) and m.group(1).startswith("-"):
            # An option whose name overflows the description column, with one space before the text.
            tight = TIGHT.match(line)
            if tight:
                m = ITEM.match("  " + tight.group(1) + "  " + tight.group(2))
        if indent >= 2 and m and (m.group(2) or m.group(1).startswith("-")):
            out.append(".TP")
            out.append(term(m.group(1)))
            if m.group(2):
                out.append(esc(m.group(2)))
                desc_col = line.index(m.group(2))
            else:
                desc_col = indent + 4
            para = False
            continue
        desc_col = None
        if indent == 0 and line.rstrip().endswith(":") and len(line) < 60:
            out.append(".PP")
            out.append("\\fB" + esc(line.rstrip()) + "\\fR")
            para = False
            continue
        if re.match(r"^[Uu]sage: ", line):  # a further form (e.g. one benchmark's)
            out.append(".PP")
            out.append(synopsis(line, ""))
            while lines and re.match(r"^\s+\[", lines[0]):  # its options go on
                out.append(esc(lines.pop(0).strip()))
            out.append(".PP")
            para = True
            continue
        if indent >= 2 and COMMAND.match(line):  # an example: verbatim
            out.append(".nf")
            out.append(".RS 4")
            out.append(esc(line.strip()))
            out.append(".RE")
            out.append(".fi")
            para = False
            continue
        if indent >= 2:  # indented prose: an indented paragraph
            if not para:
                out.append(".IP")
                para = True
            out.append(esc(line.strip()))
            continue
        if not para:
            out.append(".PP")
            para = True
        out.append(esc(line.strip()))
    return out


def synopsis(line, prefix):
    """'usage: recolab-cli evolve ARGS' -> bold program and command, the rest as written."""
    rest = re.sub(r"^[Uu]sage:\s*", "", line.strip())
    parts = rest.split(" ")
    parts[0] = os.path.basename(parts[0])  # Qt prints the path the program was started with
    n = 1
    while n < len(parts) and prefix and n < len(prefix.split(" ")):
        n += 1
    head = " ".join(parts[:n])
    tail = " ".join(parts[n:])
    return "\\fB" + esc(head) + "\\fR " + esc(tail)


def header(name, version):
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc) if epoch else \
        datetime.datetime.now(datetime.timezone.utc)
    return [
        '.\\" Generated by packaging/manpage.py from the output of "%s --help"; do not edit.' % name,
        '.TH %s 1 "%s" "ReCoLab %s" "User Commands"' % (name.upper(), when.strftime("%Y-%m-%d"), version),
        ".SH NAME",
        "%s \\- %s" % (esc(name), esc(NAMES[name])),
    ]


def footer(name):
    return [
        ".SH FILES",
        ".TP",
        "\\fI/usr/share/recolab/\\fR",
        "Shipped arenas, presets and example robots (\\fBrecolab\\-cli info\\fR prints where they are looked up).",
        ".SH AUTHORS",
        "The ReCoLab developers <recolab\\-dev@lists.recolab.org>.",
        ".SH COPYRIGHT",
        "ReCoLab is free software under the GNU General Public License, version 3 or later; see",
        "\\fI/usr/share/doc/recolab/copyright\\fR.",
        ".SH SEE ALSO",
        "\\fB%s\\fR(1)" % SEE_ALSO[name],
        ".PP",
        "The user guide (docs/guide.md) and the file formats (docs/formats.md) in ReCoLab's source.",
    ]


def cli_page(program):
    name = "recolab-cli"
    version = run(program, "--version").split()[-1]
    overview = run(program, "--help").splitlines()
    commands = []
    in_commands = False
    intro = []
    for line in overview[1:]:
        if line.strip() == "commands:":
            in_commands = True
            continue
        if in_commands:
            m = ITEM.match(line)
            if m and line.startswith("  "):
                commands.append((m.group(1), m.group(2) or ""))
                continue
            if not line.strip():
                in_commands = False
            continue
        intro.append(line)
    if not commands:
        sys.exit("manpage.py: no commands found in '%s --help'" % program)
    page = header(name, version)
    page += [".SH SYNOPSIS", "\\fBrecolab\\-cli\\fR \\fICOMMAND\\fR [\\fIoptions\\fR]",
             ".br", "\\fBrecolab\\-cli\\fR \\fBhelp\\fR | \\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR"]
    page += [".SH DESCRIPTION"] + body(intro)
    page += [".SH OPTIONS",
             ".TP", "\\fB\\-h\\fR, \\fB\\-\\-help\\fR, \\fBhelp\\fR",
             "Print the list of commands; after a command, describe that command.",
             ".TP", "\\fB\\-\\-version\\fR, \\fBversion\\fR", "Print the version."]
    page += [".SH COMMANDS", "Each command prints this description with \\fBrecolab\\-cli\\fR \\fICOMMAND\\fR "
             "\\fB\\-\\-help\\fR."]
    for command, summary in commands:
        usage = run(program, command, "--help").splitlines()
        page.append('.SS "%s"' % command)
        page.append(esc(summary[0].upper() + summary[1:] + ".") if summary else "")
        first = 0
        while first < len(usage) and not usage[first].lower().startswith("usage:"):
            first += 1
        if first < len(usage):
            page += [".PP", synopsis(usage[first], "recolab-cli " + command)]
            usage = usage[first + 1:]
            # The synopsis goes on over indented lines: more options, or another form of the command.
            while usage and usage[0].startswith(" ") and usage[0].strip():
                more = usage.pop(0).strip()
                if more.startswith("recolab-cli"):
                    page += [".br", synopsis(more, "recolab-cli " + command)]
                else:
                    page.append(esc(more))
        page += body(usage)
        if command == "bench":
            # Every benchmark target of this build, with its own help.
            for target_line in run(program, "bench", "list").splitlines():
                target = target_line.split()[0] if target_line.strip() else ""
                if not target:
                    continue
                page.append('.SS "bench %s"' % target)
                summary = target_line.split(None, 1)[1].strip() if len(target_line.split(None, 1)) > 1 else ""
                page.append(esc(summary[:1].upper() + summary[1:] + ".") if summary else "")
                page += body(run(program, "bench", target, "--help").splitlines())
    page += [".SH EXIT STATUS",
             "0 on success, 1 for bad input (a file that cannot be read or is invalid), 2 for misuse of a "
             "command (printed with its usage), 3 for an internal error; \\fBevolve\\fR and \\fBresume\\fR "
             "exit with 130 when stopped by a signal."]
    page += footer(name)
    return page


def gui_page(program):
    name = "recolab"
    version = run(program, "--version").split()[-1]
    text = run(program, "--help").splitlines()
    usage = text[0] if text and text[0].lower().startswith("usage:") else "Usage: recolab [options] [file]"
    rest = text[1:]
    # Qt's help: description, "Options:" with items, "Arguments:" with items.
    desc, options, arguments = [], [], []
    section = desc
    for line in rest:
        if line.strip() == "Options:":
            section = options
            continue
        if line.strip() == "Arguments:":
            section = arguments
            continue
        section.append(line)
    page = header(name, version)
    page += [".SH SYNOPSIS", synopsis(usage, "recolab")]
    page += [".SH DESCRIPTION"] + body(desc)
    page += [".SH OPTIONS"] + body(options)
    if arguments:
        page += [".SH ARGUMENTS"] + body(arguments)
    page += [".SH ENVIRONMENT", ".TP", "\\fBQT_QPA_PLATFORM\\fR",
             "Qt's platform plugin (\\fBxcb\\fR, \\fBwayland\\fR, ...). Without a display, run the workbench under "
             "\\fBxvfb\\-run\\fR(1), e.g. for \\fB\\-\\-screenshot\\fR.",
             ".SH EXAMPLES", ".nf", ".RS 4", "recolab run.db",
             "xvfb\\-run \\-a recolab run.db \\-\\-view plots \\-\\-screenshot plots.png", ".RE", ".fi"]
    page += footer(name)
    return page


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("cli", "gui"):
        sys.exit(__doc__)
    kind, program, output = sys.argv[1:]
    page = cli_page(program) if kind == "cli" else gui_page(program)
    text = "\n".join(line for line in page if line != "") + "\n"
    if "QStandardPaths" in text or "XDG_RUNTIME_DIR" in text:
        sys.exit("manpage.py: diagnostic text in the help output of %s" % program)
    with open(output, "w", encoding="utf-8") as f:
        f.write(text)


if __name__ == "__main__":
    main()
