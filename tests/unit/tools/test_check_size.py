#!/usr/bin/env python3
"""tools/check-size on small trees written here: it must name a file over the limit and a function over
the limit, in C++, JavaScript and Python, and pass what is at the limit; the braces of namespaces,
classes, initializers and constructor initializer lists must not be taken for function bodies."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools", "check-size")


def cxx_function(name, body_lines):
    # the opening brace on the first line, the closing one body_lines + 2 lines below it: that is its size
    return f"int {name}(int x) {{\n" + "  x += 1;\n" * body_lines + "  return x;\n}\n"


class CheckSize(unittest.TestCase):
    def run_on(self, files):
        with tempfile.TemporaryDirectory() as repo:
            for name, text in files.items():
                os.makedirs(os.path.dirname(os.path.join(repo, name)), exist_ok=True)
                with open(os.path.join(repo, name), "w") as f:
                    f.write(text)
            r = subprocess.run([sys.executable, CHECKER, "--repo", repo], capture_output=True, text=True)
            return r.returncode, r.stdout

    def test_names_a_function_over_80_lines_and_passes_one_of_80(self):
        code, out = self.run_on({"a.cpp": cxx_function("at_limit", 78) + cxx_function("over", 79)})
        self.assertEqual(code, 1, out)
        self.assertIn("FUNCTION a.cpp:", out)
        self.assertIn("over: 81 lines", out)
        self.assertNotIn("at_limit", out)

    def test_names_a_file_over_500_lines(self):
        code, out = self.run_on({"src/long.hpp": "// x\n" * 501, "src/ok.hpp": "// x\n" * 500})
        self.assertEqual(code, 1, out)
        self.assertIn("FILE src/long.hpp: 501 lines", out)
        self.assertNotIn("ok.hpp", out)

    def test_namespaces_classes_initializers_and_init_lists_are_not_functions(self):
        body = "".join(f"  int v{i} = {i};\n" for i in range(90))
        text = ("namespace a {\nnamespace {\nconstexpr int kTable[] = {\n" + "  1,\n" * 90 + "};\n}  // namespace\n"
                "template <class T>\nstruct Holder {\n" + body + "};\n"
                "class Widget : public Base {\n public:\n  Widget(int x) : a_{x}, b_{\n" + "    1,\n" * 90 +
                "  } {\n    a_ += 1;\n  }\n\n private:\n  int a_;\n  std::vector<int> b_;\n};\n"
                "enum class E : int {\n" + "  e,\n" * 90 + "};\n}  // namespace a\n")
        code, out = self.run_on({"b.cpp": text})
        self.assertEqual(code, 0, out)

    def test_a_constructor_body_after_its_initializer_list_is_measured(self):
        text = "Widget::Widget(int x)\n    : a_{x}, b_(x) {\n" + "  a_ += 1;\n" * 85 + "}\n"
        code, out = self.run_on({"c.cpp": text})
        self.assertEqual(code, 1, out)
        self.assertIn("Widget::Widget: 86 lines", out)

    def test_braces_in_strings_and_comments_do_not_count(self):
        # an opening brace the scanner took for code would swallow the next function
        for literal in ('"{"', "'{'", 'R"x({)x"', "// {", "/* { */"):
            text = "void f() {\n  auto s = " + literal + "\n  ;\n}\n" + cxx_function("over", 80)
            code, out = self.run_on({"d.cpp": text})
            self.assertEqual(code, 1, literal + ": " + out)
            self.assertIn("over: 82 lines", out, literal)
            self.assertNotIn(" f:", out)

    def test_python_and_javascript_functions(self):
        py = "def long_one():\n" + "    x = 1\n" * 81 + "\n\ndef short():\n    return 1\n"
        js = "function longOne(a) {\n" + "  a += 1;\n" * 81 + "}\nconst ok = (b) => {\n  return b;\n};\n"
        code, out = self.run_on({"tool.py": py, "peer.js": js})
        self.assertEqual(code, 1, out)
        self.assertIn("tool.py:1 long_one: 81 lines", out)
        self.assertIn("peer.js:1 longOne: 82 lines", out)
        self.assertNotIn("short", out)
        self.assertNotIn(" ok", out)

    def test_generated_and_vendored_code_is_left_out(self):
        long_text = cxx_function("generated", 100)
        code, out = self.run_on({"build/gen.cpp": long_text, "node_modules/x.js": long_text, "ok.cpp": "int x;\n"})
        self.assertEqual(code, 0, out)


if __name__ == "__main__":
    unittest.main()
