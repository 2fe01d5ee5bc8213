"""The documentation (doc/) cannot drift from the code.

1. Every style and command that cpp-shim/register.cpp registers has its page, named as LAMMPS
   names its pages (`pair_style sph/taitwater` -> doc/pair_sph_taitwater.md, `fix sph/stationary`
   -> doc/fix_sph_stationary.md, `atom_style sph` -> doc/atom_style_sph.md, command `plugin` ->
   doc/plugin.md); a `meso` alias is named in its style's page. doc/README.md links every page,
   and every page has LAMMPS' sections (Syntax, Examples, Description, Restrictions, Related
   commands, Default).
   Every link in README.md and doc/*.md that points into the repository resolves (the file
   exists; an #anchor names a heading of it, as GitHub makes anchors); README.md is at most 250
   lines and links the page of every registered style and every report page (REPORT_PAGES, which
   need not have the six sections).
2. Every code block of a style page is run, unless it is in the Syntax section (which shows
   placeholders) or marked `<!-- doc-test: skip -->`:
   - a ```lammps block is put into a template deck (tests/doc_decks/<template>.lmp, at the line
     `#@example`; `#@box` stands for tests/doc_decks/box.lmp) and run by bin/lmp-dmp;
   - a ```sh block runs in bash with the checkout's bin/ first on PATH;
   - a ```python block runs in Debian's python3 with the checkout's python/ on PYTHONPATH.
   A block must run cleanly, unless a ```text block follows it: that is its expected output.
   An `ERROR...` line there must equal an ERROR line of the run (without LAMMPS' source-file
   suffix), and the run must fail; every other line must appear in the output. In both, `…`
   matches anything.
   An HTML comment before a block sets how it runs, for that block and the ones after it on the
   same page: `<!-- doc-test: TEMPLATE [name=value ...] [np=N] [binary=dmp|pluginref] -->`
   (name=value are LAMMPS variables for the template, e.g. units=si a=1e-4). `<!-- doc-test:
   file NAME -->` writes the next block to NAME in the work directory instead of running it.
   The installed plugin path /usr/lib/<multiarch>/lammps/plugins/libdmpplugin.so in a block is
   replaced by the checkout's target/release/libdmpplugin.so.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_docs -v
"""
import glob
import os
import re
import shlex
import subprocess
import unittest

from tests import lmptest
from tests.lmptest import BINARIES, PLUGIN, PYTHON, PYTHON_DIR, ROOT, run, workdir

DOC = os.path.join(ROOT, "doc")
DECKS = os.path.join(ROOT, "tests", "doc_decks")
INSTALLED_PLUGIN = re.compile(r"/usr/lib/[a-z0-9_]+-linux-gnu[a-z0-9_]*/lammps/plugins/libdmpplugin\.so")
SECTIONS = ["Syntax", "Examples", "Description", "Restrictions", "Related commands", "Default"]
# pages that document no registered style but must exist
EXTRA_PAGES = ["README.md", "lmp-dmp.md", "python.md"]
# reports and reference pages without LAMMPS' six sections (their code blocks are not run; the
# numbers in them are what the scripts they name printed)
REPORT_PAGES = ["README.md", "conventions.md", "validation.md", "performance.md", "reliability.md",
                "differences.md", "development.md", "install.md", "platforms.md"]
README = os.path.join(ROOT, "README.md")
README_MAX_LINES = 250
LINK = re.compile(r"\]\(([^()\s]+)\)")
# registered styles whose pages are still to be written (issue #6's, by the engineer who wrote
# the styles): each must get its page, and leave this list when it does
PENDING = set()
SOURCE_SUFFIX = re.compile(r" \((?:/[^()]*|src/[^()]*|cpp-shim/[^()]*)\.(?:cpp|h):\d+\)$")
ERROR_PREFIX = re.compile(r"^ERROR(?: on proc \d+)?: ")


# ---------------------------------------------------------------------------------------
# what register.cpp registers


def registered_styles():
    """[(kind, name, alias or None)] of every style and command the package registers."""
    return lmptest.registered_entries()


# the LAMMPS commands register.cpp wraps (lmptest.WRAPPED_LAMMPS_COMMANDS) have no page of
# their own: the page named here says what the wrapper adds
WRAPPER_PAGES = {"read_restart": "reliability.md"}


def page_of(kind, name):
    stem = name.replace("/", "_")
    return stem + ".md" if kind == "command" else "%s_%s.md" % (kind, stem)


# ---------------------------------------------------------------------------------------
# reading a page


class Block:
    def __init__(self, lang, text, section, line, directive):
        self.lang, self.text, self.section, self.line, self.directive = lang, text, section, line, directive
        self.expect = None  # the ```text block that follows, if any


FENCE = re.compile(r"^```(\w*)\s*$")
DIRECTIVE = re.compile(r"^<!--\s*doc-test:\s*(.*?)\s*-->\s*$")


def parse_page(path):
    """(sections in order, code blocks) of a Markdown page."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    sections, blocks = [], []
    section, pending, k = None, None, 0
    last = None  # the previous block, to attach a ```text block to it
    between = 0  # non-blank lines since the previous block
    while k < len(lines):
        line = lines[k]
        m = FENCE.match(line)
        if line.startswith("## "):
            section = line[3:].strip()
            sections.append(section)
            last = None
        elif DIRECTIVE.match(line):
            pending = DIRECTIVE.match(line).group(1)
        elif m:
            lang, start = m.group(1), k
            k += 1
            body = []
            while k < len(lines) and not FENCE.match(lines[k]):
                body.append(lines[k])
                k += 1
            text = "\n".join(body) + "\n"
            if lang == "text" and pending is None and last is not None and between <= 2 and last.expect is None:
                last.expect = text
            else:
                b = Block(lang, text, section, start + 1, pending)
                blocks.append(b)
                last = b
            pending = None
            between = 0
            k += 1
            continue
        elif line.strip():
            between += 1
        k += 1
    return sections, blocks


# ---------------------------------------------------------------------------------------
# running a block


def template(name):
    path = os.path.join(DECKS, name + ".lmp")
    if not os.path.isfile(path):
        raise AssertionError("no doc-test template tests/doc_decks/%s.lmp" % name)
    with open(path) as fh:
        text = fh.read()
    with open(os.path.join(DECKS, "box.lmp")) as fh:
        return text.replace("#@box\n", fh.read())


def parse_directive(text):
    """{'template': ..., 'vars': {...}, 'np': n, 'binary': ...} or {'file': name} or {'skip': True}."""
    words = shlex.split(text)
    if not words:
        raise AssertionError("empty doc-test directive")
    if words[0] == "skip":
        return {"skip": True}
    if words[0] == "file":
        return {"file": words[1]}
    d = {"template": words[0], "vars": {}, "np": 1, "binary": "dmp"}
    for w in words[1:]:
        key, _, value = w.partition("=")
        if key == "np":
            d["np"] = int(value)
        elif key == "binary":
            d["binary"] = value
        else:
            d["vars"][key] = value
    return d


def normalize_error(line):
    return SOURCE_SUFFIX.sub("", ERROR_PREFIX.sub("ERROR: ", line.strip()))


def wildcard(line):
    return re.compile(".*".join(re.escape(p) for p in line.split("…")))


class Page:
    """The state of one page's doc-test run: its work directory and current settings."""

    def __init__(self, name):
        self.name = name
        self.cwd = workdir("doc_" + name)
        self.settings = None

    def run_block(self, b):
        text = INSTALLED_PLUGIN.sub(os.path.realpath(PLUGIN), b.text)
        s = self.settings
        if b.lang == "lammps":
            if not s or "template" not in s:
                raise AssertionError("a lammps block without a doc-test directive before it")
            deck = template(s["template"])
            if "#@example\n" not in deck:
                raise AssertionError("template %s has no #@example line" % s["template"])
            deck = deck.replace("#@example\n", text)
            args = ["-var", "plugin", PLUGIN]
            for k, v in s["vars"].items():
                args += ["-var", k, v]
            r = run(deck, binary=BINARIES[s["binary"]], np=s["np"], cwd=self.cwd, args=args, timeout=120)
            return r.rc, r.output, [normalize_error(l) for l in r.output.splitlines() if ERROR_PREFIX.match(l)]
        env = dict(os.environ)
        env.pop("DMP_PLUGIN", None)
        if b.lang == "sh":
            env["PATH"] = os.path.join(ROOT, "bin") + os.pathsep + env["PATH"]
            cmd = ["bash", "-c", "set -o pipefail\n" + text]
        elif b.lang == "python":
            env["PYTHONPATH"] = PYTHON_DIR
            cmd = [PYTHON, "-c", text]
        else:
            raise AssertionError("a ```%s block: the doc test runs lammps, sh and python blocks "
                                 "(mark others <!-- doc-test: skip -->)" % (b.lang or "(no language)"))
        p = subprocess.run(cmd, cwd=self.cwd, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                           text=True, timeout=120)
        out = p.stdout + p.stderr
        return p.returncode, out, [normalize_error(l) for l in out.splitlines() if ERROR_PREFIX.match(l)]


def pages():
    return sorted(os.path.basename(p) for p in glob.glob(os.path.join(DOC, "*.md")))


def external(target):
    return re.match(r"^[a-z][a-z0-9+.-]*:", target) is not None


def anchors(path):
    """The anchors GitHub gives the headings of a Markdown file (lower case, punctuation other
    than - and _ dropped, spaces to -, a repeated heading numbered -1, -2, ...)."""
    seen, out = {}, set()
    in_code = False
    with open(path) as fh:
        for line in fh:
            if line.startswith("```"):
                in_code = not in_code
            m = None if in_code else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if not m:
                continue
            slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
            k = seen.get(slug, 0)
            seen[slug] = k + 1
            out.add(slug if k == 0 else "%s-%d" % (slug, k))
    return out


def broken_links(path):
    """[(target, what is wrong)] of the links of a Markdown file that point into the repository:
    a file or folder that does not exist, or an anchor that no heading of the target has.
    Links to other sites (http:, https:, mailto:) are not followed."""
    with open(path) as fh:
        text = fh.read()
    # code spans and blocks show syntax, not links
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)
    bad = []
    for target in LINK.findall(text):
        if external(target):
            continue
        file, _, anchor = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
        if not os.path.exists(dest):
            bad.append((target, "no such file"))
        elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
            bad.append((target, "no heading with the anchor #%s" % anchor))
    return bad


# ---------------------------------------------------------------------------------------


class DocPages(unittest.TestCase):
    def test_every_registered_style_has_its_page(self):
        styles = registered_styles()
        kinds = {k for k, _, _ in styles}
        self.assertTrue({"pair", "bond", "fix", "compute", "atom_style", "command"} <= kinds, kinds)
        have = set(pages())
        for kind, name, alias in styles:
            with self.subTest(style="%s %s" % (kind, name)):
                page = page_of(kind, name)
                if page in PENDING:
                    self.assertNotIn(page, have, "doc/%s exists: remove it from PENDING in tests/test_docs.py" % page)
                    continue
                self.assertIn(page, have, "%s %s has no page doc/%s" % (kind, name, page))
                with open(os.path.join(DOC, page)) as fh:
                    text = fh.read()
                self.assertIn(name, text)
                if alias:
                    self.assertIn("`%s`" % alias if kind != "atom_style" else alias, text,
                                  "doc/%s does not name the alias %s" % (page, alias))
        for page in EXTRA_PAGES:
            self.assertIn(page, have)
        self.assertEqual(set(WRAPPER_PAGES), lmptest.WRAPPED_LAMMPS_COMMANDS)
        for cmd, page in WRAPPER_PAGES.items():
            with open(os.path.join(DOC, page)) as fh:
                self.assertIn("`%s`" % cmd, fh.read(), "doc/%s does not say what the %s wrapper adds" % (page, cmd))
        registered = {page_of(k, n) for k, n, _ in styles}
        self.assertEqual(PENDING - registered, set(), "PENDING names pages of styles that are not registered")

    def test_index_links_every_page_and_links_resolve(self):
        with open(os.path.join(DOC, "README.md")) as fh:
            index = fh.read()
        linked = set(re.findall(r"\]\(([^)#]+\.md)(?:#[^)]*)?\)", index))
        for page in pages():
            if page != "README.md":
                self.assertIn(page, linked, "doc/README.md does not link %s" % page)
        for page in pages():
            for target, problem in broken_links(os.path.join(DOC, page)):
                with self.subTest(page=page, link=target):
                    self.fail("doc/%s links %s: %s" % (page, target, problem))

    def test_readme_is_short_and_its_links_resolve(self):
        with open(README) as fh:
            text = fh.read()
        n = len(text.splitlines())
        self.assertLessEqual(n, README_MAX_LINES, "README.md has %d lines, at most %d" % (n, README_MAX_LINES))
        links = [t for t in LINK.findall(text) if not external(t)]
        self.assertGreater(len(links), 20, "README.md links fewer pages than it should")
        for target, problem in broken_links(README):
            with self.subTest(link=target):
                self.fail("README.md links %s: %s" % (target, problem))

    def test_readme_links_every_style_page_and_report(self):
        with open(README) as fh:
            linked = {os.path.normpath(t.split("#")[0]) for t in LINK.findall(fh.read()) if not external(t)}
        want = {page_of(k, n) for k, n, _ in registered_styles()} | set(REPORT_PAGES) - {"README.md"}
        want |= {"README.md", "lmp-dmp.md", "python.md"}
        for page in sorted(want):
            with self.subTest(page=page):
                self.assertIn(os.path.join("doc", page), linked, "README.md does not link doc/%s" % page)

    def test_pages_have_the_lammps_sections(self):
        for page in pages():
            if page in REPORT_PAGES:
                continue
            with self.subTest(page=page):
                sections, blocks = parse_page(os.path.join(DOC, page))
                with open(os.path.join(DOC, page)) as fh:
                    first = fh.readline()
                self.assertTrue(first.startswith("# "), "doc/%s must start with a '# title' line" % page)
                self.assertEqual([s for s in sections if s in SECTIONS], SECTIONS,
                                 "doc/%s: sections %s, LAMMPS' are %s" % (page, sections, SECTIONS))
                self.assertTrue(any(b.section == "Syntax" for b in blocks), "doc/%s has no syntax block" % page)
                self.assertTrue(any(b.section == "Examples" for b in blocks), "doc/%s has no example" % page)

    def check_page(self, page):
        sections, blocks = parse_page(os.path.join(DOC, page))
        state = Page(page[:-3])
        ran = 0
        for b in blocks:
            d = parse_directive(b.directive) if b.directive else None
            if d and "file" in d:
                with open(os.path.join(state.cwd, d["file"]), "w") as fh:
                    fh.write(INSTALLED_PLUGIN.sub(os.path.realpath(PLUGIN), b.text))
                continue
            if d and d.get("skip"):
                continue
            if d:
                state.settings = d
            if b.section == "Syntax" or b.lang not in ("lammps", "sh", "python"):
                if b.section != "Syntax" and b.lang not in ("text", ""):
                    self.fail("doc/%s line %d: a ```%s block that the doc test cannot run" % (page, b.line, b.lang))
                continue
            ran += 1
            where = "doc/%s line %d" % (page, b.line)
            rc, out, errors = state.run_block(b)
            tail = out[-2500:]
            if b.expect is None:
                self.assertEqual(rc, 0, "%s: the example fails:\n%s" % (where, tail))
                self.assertEqual(errors, [], "%s: ERROR in the example:\n%s" % (where, tail))
                continue
            want = [l for l in b.expect.splitlines() if l.strip()]
            want_errors = [normalize_error(l) for l in want if ERROR_PREFIX.match(l)]
            if want_errors:
                self.assertNotEqual(rc, 0, "%s: documented to fail, but it ran:\n%s" % (where, tail))
            else:
                self.assertEqual(rc, 0, "%s: the example fails:\n%s" % (where, tail))
            for w in want_errors:
                self.assertTrue(any(wildcard(w).fullmatch(e) for e in errors),
                                "%s: documented error not printed:\n%s\nERROR lines:\n%s\n--- output:\n%s"
                                % (where, w, "\n".join(errors) or "(none)", tail))
            for w in want:
                if not ERROR_PREFIX.match(w):
                    self.assertRegex(out, wildcard(w.strip()), "%s: documented output line not printed" % where)
        self.assertGreater(ran, 0, "doc/%s: no example ran" % page)


def _make(page):
    def test(self):
        self.check_page(page)
    return test


for _page in pages():
    if _page not in REPORT_PAGES:
        setattr(DocPages, "test_examples_of_" + re.sub(r"\W", "_", _page[:-3]), _make(_page))

if __name__ == "__main__":
    unittest.main()
