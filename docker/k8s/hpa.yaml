# More replicas when the planners keep the CPUs busy (each pod asks for 2 cores).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: waypath
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: waypath
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
