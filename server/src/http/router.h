// Router: (method, path pattern) -> handler. Patterns are segment lists with "{name}" placeholders,
// e.g. "/v1/runs/{id}/result". A known path with an unknown method yields the allowed methods (405).
// Every route declares the query parameters it takes; the handler gets them as a Query, which refuses
// any other parameter (400), so an endpoint cannot accept unknown parameters by forgetting to check.
// Every route also says where its handler runs: on the HTTP thread, or (slow analysis) on a pool thread.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "http/http_message.h"
#include "http/query.h"
#include "http/url.h"

namespace wetgran::server {

using PathParams = std::vector<std::string>;  // placeholder values, in pattern order
using Handler = std::function<HttpResponse(const HttpRequest&, const Query&, const PathParams&)>;

// Where a route's handler runs: on the HTTP thread that read the request, or on the Api's AnalysisPool
// (analysis_pool.h) for handlers that can take seconds.
enum class RouteThread { Http, AnalysisPool };

class Router {
 public:
  // `query` lists every query parameter the endpoint takes (empty: none).
  void add(std::string method, std::string_view pattern, std::vector<std::string> query, Handler handler,
           RouteThread thread = RouteThread::Http);

  struct Match {
    const Handler* handler = nullptr;                 // null: no route for this method
    const std::vector<std::string>* query = nullptr;  // the route's query parameters, with handler
    RouteThread thread = RouteThread::Http;           // where the handler runs, with handler
    PathParams params;
    bool path_known = false;                          // some route has this path
    std::string allowed;                              // "GET, HEAD, DELETE" when path_known
  };
  // HEAD matches GET routes.
  Match match(const std::string& method, const std::vector<std::string>& segments) const;

  // (method, pattern) of every route, for the OpenAPI consistency test.
  std::vector<std::pair<std::string, std::string>> routes() const;
  // The query parameters of the route (method, pattern); empty for an unknown route.
  std::vector<std::string> query_parameters(std::string_view method, std::string_view pattern) const;

 private:
  struct Route {
    std::string method, pattern;
    std::vector<std::string> segments;
    std::vector<std::string> query;
    Handler handler;
    RouteThread thread;
  };
  std::vector<Route> routes_;
};

}  // namespace wetgran::server
