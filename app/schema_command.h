// `mmrl schema`: the declared result records (common/records.h and the store's unit rows) as one
// JSON object, with the files that carry each, for readers outside C++ (reports/mmrl_schema.py).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace mmrl::app {

class Cluster;

struct SchemaRequest {
  bool markdown = false;
};
CLI::App* AddSchemaCommand(CLI::App& app, SchemaRequest& request);
int SchemaCommand(const SchemaRequest& request, Cluster*);

/// The JSON `mmrl schema` prints: {"mmrl": version, "records": {name: {"carried_in": ..., "fields": [...]}}}.
std::string SchemaText();
/// The same as Markdown tables (docs/records.md).
std::string SchemaMarkdown();

}  // namespace mmrl::app
