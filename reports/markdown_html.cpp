#include <sstream>
#include <vector>

#include "reports/report_parts.h"

namespace mmrl::reports {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// Inline markup: `code`, **bold**, ![alt](src), [text](href); everything else escaped.
std::string Inline(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] == '`') {
      const std::size_t end = s.find('`', i + 1);
      if (end != std::string::npos) {
        out += "<code>" + Escape(s.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    if (s.compare(i, 2, "**") == 0) {
      const std::size_t end = s.find("**", i + 2);
      if (end != std::string::npos) {
        out += "<strong>" + Inline(s.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    }
    const bool image = s.compare(i, 2, "![") == 0;
    if (image || s[i] == '[') {
      const std::size_t close = s.find("](", i);
      const std::size_t end = close == std::string::npos ? close : s.find(')', close);
      if (end != std::string::npos) {
        const std::string text = s.substr(i + (image ? 2 : 1), close - i - (image ? 2 : 1));
        const std::string target = Escape(s.substr(close + 2, end - close - 2));
        out += image ? "<img src=\"" + target + "\" alt=\"" + Escape(text) + "\">"
                     : "<a href=\"" + target + "\">" + Inline(text) + "</a>";
        i = end + 1;
        continue;
      }
    }
    out += Escape(std::string(1, s[i]));
    ++i;
  }
  return out;
}

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < row.size(); ++i) {  // skip the leading '|'
    if (row[i] == '|') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += row[i];
    }
  }
  for (auto& c : cells) {
    const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    c = a == std::string::npos ? "" : c.substr(a, b - a + 1);
  }
  return cells;
}

}  // namespace

std::string MarkdownToHtml(const std::string& markdown, const std::string& title) {
  std::string h = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Escape(title) +
                  "</title>\n<style>body{font-family:sans-serif;max-width:64em;margin:2em auto;padding:0 1em;"
                  "line-height:1.45}table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #bbb;"
                  "padding:.25em .55em}td{text-align:right}td:first-child{text-align:left}th{background:#eee}"
                  "img{max-width:100%}code,pre{background:#f4f4f4}pre{padding:.6em;overflow-x:auto}</style>"
                  "</head><body>\n";
  std::istringstream in(markdown);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size();) {
    const std::string& l = lines[i];
    if (l.rfind("```", 0) == 0) {
      h += "<pre>";
      for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) h += Escape(lines[i]) + "\n";
      h += "</pre>\n";
      ++i;
    } else if (l.rfind("#", 0) == 0) {
      const std::size_t level = l.find_first_not_of('#');
      h += "<h" + std::to_string(level) + ">" + Inline(l.substr(level + 1)) + "</h" + std::to_string(level) + ">\n";
      ++i;
    } else if (l.rfind("|", 0) == 0) {
      h += "<table>\n<tr>";
      for (const auto& c : Cells(l)) h += "<th>" + Inline(c) + "</th>";
      h += "</tr>\n";
      for (i += 2; i < lines.size() && lines[i].rfind("|", 0) == 0; ++i) {  // skip the |---| row
        h += "<tr>";
        for (const auto& c : Cells(lines[i])) h += "<td>" + Inline(c) + "</td>";
        h += "</tr>\n";
      }
      h += "</table>\n";
    } else if (l.rfind("- ", 0) == 0) {
      h += "<ul>\n";
      for (; i < lines.size() && lines[i].rfind("- ", 0) == 0; ++i)
        h += "<li>" + Inline(lines[i].substr(2)) + "</li>\n";
      h += "</ul>\n";
    } else if (l.empty()) {
      ++i;
    } else {
      std::string para;
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] != '#' && lines[i][0] != '|' &&
             lines[i].rfind("- ", 0) != 0 && lines[i].rfind("```", 0) != 0;
           ++i) {
        para += (para.empty() ? "" : " ") + lines[i];
      }
      h += "<p>" + Inline(para) + "</p>\n";
    }
  }
  // Marks the page once loaded with how many figures rendered ("3/3"), for the browser test and
  // for anyone checking a report by script; it writes nothing to the console.
  h += "<script>window.addEventListener('load',function(){var i=Array.prototype.slice.call(document.images);"
       "document.body.setAttribute('data-figures',i.filter(function(x){return x.complete&&x.naturalWidth>0;}).length"
       "+'/'+i.length);});</script>\n";
  return h + "</body></html>\n";
}

}  // namespace mmrl::reports
