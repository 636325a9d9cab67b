#include "app/prm_text.h"

#include "app/input.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace granscale::app
{
  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto a = s.find_first_not_of(" \t\r");
      if (a == std::string::npos)
        return "";
      const auto b = s.find_last_not_of(" \t\r");
      return s.substr(a, b - a + 1);
    }

    /// "subsection" and the like are keywords only as whole words.
    bool starts_with_word(const std::string &line, const std::string &word)
    {
      return line.compare(0, word.size(), word) == 0 &&
             (line.size() == word.size() || line[word.size()] == ' ' || line[word.size()] == '\t');
    }

    /// Single-character edits (insert, delete, replace) from a to b, ignoring case.
    std::size_t edit_distance(const std::string &a, const std::string &b)
    {
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (std::size_t i = 1; i <= a.size(); ++i)
        {
          std::size_t diagonal = row[0];
          row[0] = i;
          for (std::size_t j = 1; j <= b.size(); ++j)
            {
              const std::size_t above = row[j];
              const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                std::tolower(static_cast<unsigned char>(b[j - 1]));
              row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
              diagonal = above;
            }
        }
      return row[b.size()];
    }

    /// The text between `open` and the next `close` after `after` in `message`, or empty.
    std::string between(const std::string &message, const std::string &after, char open, char close)
    {
      const auto at = message.find(after);
      if (at == std::string::npos)
        return "";
      const auto a = message.find(open, at + after.size());
      const auto b = a == std::string::npos ? a : message.find(close, a + 1);
      return b == std::string::npos ? "" : message.substr(a + 1, b - a - 1);
    }
  } // namespace

  std::string did_you_mean(const std::string &message, const std::string &declared)
  {
    std::string wrong;
    std::vector<std::string> candidates, shown; // shown: what the suggestion prints
    if (message.find("No entry with name") != std::string::npos ||
        message.find("no such subsection to be entered") != std::string::npos)
      {
        const bool entry = message.find("No entry with name") != std::string::npos;
        if (entry)
          wrong = between(message, "No entry with name", '<', '>');
        else
          {
            const auto at = message.find("entered:");
            wrong = at == std::string::npos ? "" : trim(message.substr(at + 8));
            const auto cut = wrong.find_first_of(" [");
            if (cut != std::string::npos)
              wrong = wrong.substr(0, cut);
          }
        // the declared names, from the Text output: `subsection NAME` and `set NAME = VALUE`
        std::istringstream in(declared);
        std::vector<std::string> path;
        for (std::string raw; std::getline(in, raw);)
          {
            const std::string line = trim(raw);
            if (starts_with_word(line, "subsection"))
              {
                const std::string name = trim(line.substr(10));
                std::string where;
                for (const auto &p : path)
                  where += p + "/";
                path.push_back(name);
                if (!entry)
                  {
                    candidates.push_back(name);
                    shown.push_back(where + name);
                  }
              }
            else if (line == "end" && !path.empty())
              path.pop_back();
            else if (entry && starts_with_word(line, "set") && line.find('=') != std::string::npos)
              {
                const std::string name = trim(line.substr(3, line.find('=') - 3));
                std::string where;
                for (const auto &p : path)
                  where += p + "/";
                candidates.push_back(name);
                shown.push_back(where + name);
              }
          }
      }
    else if (message.find("does not match the given pattern") != std::string::npos &&
             message.find("[Selection ") != std::string::npos)
      {
        const std::string lead = "The entry value ";
        const auto a = message.find(lead);
        const auto b = a == std::string::npos ? a : message.find(" for the entry named", a);
        if (b != std::string::npos)
          wrong = trim(message.substr(a + lead.size(), b - a - lead.size()));
        const std::string options = between(message, "[Selection", ' ', ']');
        std::istringstream in(options);
        for (std::string o; std::getline(in, o, '|');)
          if (!trim(o).empty())
            {
              candidates.push_back(trim(o));
              shown.push_back(trim(o));
            }
      }
    if (wrong.find(',') != std::string::npos) // a list: the first item that is not an option
      {
        std::istringstream items(wrong);
        std::string first_unknown;
        for (std::string item; std::getline(items, item, ',');)
          if (first_unknown.empty() && !trim(item).empty() &&
              std::find(candidates.begin(), candidates.end(), trim(item)) == candidates.end())
            first_unknown = trim(item);
        wrong = first_unknown;
      }
    if (wrong.empty() || candidates.empty())
      return "";
    std::size_t best = std::string::npos, best_distance = std::string::npos;
    for (std::size_t k = 0; k < candidates.size(); ++k)
      {
        const std::size_t d = edit_distance(wrong, candidates[k]);
        if (d < best_distance)
          {
            best_distance = d;
            best = k;
          }
      }
    const std::size_t allowed = std::max<std::size_t>(2, wrong.size() / 3);
    if (best == std::string::npos || best_distance == 0 || best_distance > allowed)
      return "";
    return " (did you mean '" + shown[best] + "'?)";
  }

  std::string entry_set_twice(const std::string &text)
  {
    std::istringstream in(text);
    std::string raw;
    std::vector<std::string> path;
    std::map<std::string, int> first_line;
    int number = 0;
    while (std::getline(in, raw))
      {
        ++number;
        if (trim(raw) == override_marker())
          return "";
        const int line_number = number;
        std::string line = raw;
        // continuation lines: a trailing backslash joins the next line
        while (!trim(line).empty() && trim(line).back() == '\\' && std::getline(in, raw))
          {
            ++number;
            line = trim(line);
            line.pop_back();
            line += " " + raw;
          }
        const auto hash = line.find('#');
        if (hash != std::string::npos)
          line.erase(hash);
        line = trim(line);
        if (starts_with_word(line, "subsection"))
          path.push_back(trim(line.substr(10)));
        else if (line == "end")
          {
            if (!path.empty())
              path.pop_back();
          }
        else if (starts_with_word(line, "set"))
          {
            const auto eq = line.find('=');
            if (eq == std::string::npos)
              continue; // deal.II reports the malformed line itself
            std::string key;
            for (const auto &p : path)
              key += p + "/";
            key += trim(line.substr(3, eq - 3));
            const auto [it, inserted] = first_line.emplace(key, line_number);
            if (!inserted)
              return "'" + key + "' is set on lines " + std::to_string(it->second) + " and " + std::to_string(line_number);
          }
      }
    return "";
  }

  void check_parameter_text(const std::string &file)
  {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
      throw InputError(file + ": is a directory, not a parameter file");
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    // a binary file (a checkpoint or an HDF5 file given by mistake) is named as such, not echoed
    const std::string bytes = text.str();
    for (std::size_t i = 0; i < bytes.size(); ++i)
      {
        const unsigned char c = static_cast<unsigned char>(bytes[i]);
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
          {
            char where[96];
            std::snprintf(where, sizeof where, "byte %zu is 0x%02x", i, unsigned(c));
            throw InputError(file + ": not a parameter file: it holds binary data (" + where +
                             "); a parameter file is text, 'set Name = value' inside 'subsection ... end'");
          }
      }
    const std::string twice = entry_set_twice(bytes);
    if (!twice.empty())
      throw InputError(file + ": entry " + twice + "; set each entry once (the later value would silently win)");
  }
} // namespace granscale::app
